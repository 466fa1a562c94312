# Does the pose parameterisation matter? The TS and EM4000 trackers under the
# four parameterisations of costs/pose_parameterization.h. table_ate.md gives
# accuracy, table_time.md iterations per frame and time per frame.
#   evtrack sweep --config configs/sweeps/parameterisations.yaml --out results/param --jobs 2
name: parameterisations
trials: 5
seed: 1
duration_s: -1
sequences:
  - simu_office_planar
  - simu_office_6dof
  - simu_checkerboard_6dof
  - simu_office_hover
variants:
  - {name: TS-se3, config: ../trackers/ts.yaml, overrides: {tracker.parameterization: se3}}
  - {name: TS-so3xr3, config: ../trackers/ts.yaml, overrides: {tracker.parameterization: so3xr3}}
  - {name: TS-euler, config: ../trackers/ts.yaml, overrides: {tracker.parameterization: euler}}
  - {name: TS-cayley, config: ../trackers/ts.yaml, overrides: {tracker.parameterization: cayley}}
  - {name: EM4000-se3, config: ../trackers/em4000.yaml, overrides: {tracker.parameterization: se3}}
  - {name: EM4000-so3xr3, config: ../trackers/em4000.yaml, overrides: {tracker.parameterization: so3xr3}}
  - {name: EM4000-euler, config: ../trackers/em4000.yaml, overrides: {tracker.parameterization: euler}}
  - {name: EM4000-cayley, config: ../trackers/em4000.yaml, overrides: {tracker.parameterization: cayley}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0}
