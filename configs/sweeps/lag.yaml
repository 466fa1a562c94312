# Issue 17: the lag-compensation options (representations.{ts,em}.lag_compensation,
# representations/lag_model.h) against each other and against none, on the
# built-in sequences with the ground-truth map. table_ate.md's "Lag [ms]" table
# is the fitted time offset of each cell (eval.fit_time_offset).
# Reduced: 3 s, 1 trial (`evtrack sweep --config configs/sweeps/lag.yaml --map gt`);
# the goal runs (10 s, 3 trials) are lag_goals.yaml.
name: lag
trials: 1
seed: 1
duration_s: 3.0
sequences:
  - simu_office_planar
  - simu_poster_planar
  - simu_checkerboard_planar
  - simu_office_6dof
  - simu_poster_6dof
  - simu_checkerboard_6dof
  - simu_office_hover
  - simu_boxes_6dof
variants:
  - {name: TS, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: none}}
  - {name: TS-predict, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: predict}}
  - {name: TS-warp, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: warp}}
  - {name: TS-warp_point, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: warp_point}}
  - {name: EM4000, config: ../trackers/em4000.yaml, overrides: {representations.em.lag_compensation: none}}
  - {name: EM4000-predict, config: ../trackers/em4000.yaml, overrides: {representations.em.lag_compensation: predict}}
  - {name: EM4000-warp, config: ../trackers/em4000.yaml, overrides: {representations.em.lag_compensation: warp}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0, fit_time_offset: true}
