# motion_model.yaml's EM trackers over 10 s, 3 trials, on the two checkerboard sequences (where the
# 3-s runs put the secant's EM lags beyond 3 ms), with the ground-truth map
# (`evtrack sweep --config configs/sweeps/motion_model_checkerboard.yaml --out DIR`).
name: motion_model_checkerboard
trials: 3
seed: 1
duration_s: 10.0
sequences:
  - simu_checkerboard_planar
  - simu_checkerboard_6dof
variants:
  - {name: EM4000-cv, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity}}
  - {name: EM4000-secant, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: secant_velocity}}
  - {name: EM5000-cv, config: ../trackers/em5000.yaml, overrides: {tracker.motion_model: constant_velocity}}
  - {name: EM5000-secant, config: ../trackers/em5000.yaml, overrides: {tracker.motion_model: secant_velocity}}
  - {name: EM2000-age_ramp-floor0.25-offset_free-cv, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  - {name: EM2000-age_ramp-floor0.25-offset_free-secant, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: secant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  - {name: EM3000-age_ramp-floor0.25-offset_free-cv, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  - {name: EM3000-age_ramp-floor0.25-offset_free-secant, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: secant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0, fit_time_offset: true}
