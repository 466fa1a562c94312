# The motion model (tracker.motion_model: constant_velocity | secant_velocity; solvers/vo/motion_model.h)
# for evtrack's six trackers and for EM2000 / EM3000 with the age-ramped, offset-free EM, on every
# built-in sequence with the ground-truth map (tracking only). Reduced: 3 s, 3 trials
# (`evtrack sweep --config configs/sweeps/motion_model.yaml --out DIR`); the 10-s runs are
# motion_model_goals.yaml. Each variant sets the motion model (and the EM keys it compares), so it
# does not depend on the trackers' defaults; every other key is the tracker config's. EM2000-flat /
# EM3000-flat: the paper's flat EM (their default before the secant; now age_ramp as EM4000 / EM5000).
name: motion_model
trials: 3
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
  - {name: TS-cv, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity}}
  - {name: TS-secant, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: secant_velocity}}
  - {name: EM2000-flat-cv, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM2000-flat-secant, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: secant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM3000-flat-cv, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM3000-flat-secant, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: secant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM4000-cv, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity}}
  - {name: EM4000-secant, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: secant_velocity}}
  - {name: EM5000-cv, config: ../trackers/em5000.yaml, overrides: {tracker.motion_model: constant_velocity}}
  - {name: EM5000-secant, config: ../trackers/em5000.yaml, overrides: {tracker.motion_model: secant_velocity}}
  - {name: TSEM4000-cv, config: ../trackers/tsem4000.yaml, overrides: {tracker.motion_model: constant_velocity}}
  - {name: TSEM4000-secant, config: ../trackers/tsem4000.yaml, overrides: {tracker.motion_model: secant_velocity}}
  - {name: EM2000-age_ramp-floor0.25-offset_free-cv, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  - {name: EM2000-age_ramp-floor0.25-offset_free-secant, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: secant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  - {name: EM3000-age_ramp-floor0.25-offset_free-cv, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  - {name: EM3000-age_ramp-floor0.25-offset_free-secant, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: secant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0, fit_time_offset: true}
