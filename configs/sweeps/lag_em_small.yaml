# Issue 17, EM2000 / EM3000: ramp settings beyond lag_em.yaml's (the age ramp at floor 0.25 drifted with
# 2000-3000 events: README "Lag"): a higher ramp_floor (0.5, 0.75) and the rank ramp, offset-free, on
# every built-in sequence with the ground-truth map, 3 s, 3 trials
# (`evtrack sweep --config configs/sweeps/lag_em_small.yaml --out DIR`; --map gt from the sequences'
# ground-truth depth). Every variant sets the EM keys it compares, so it does not depend on the
# trackers' defaults.
# Every variant pins tracker.motion_model: constant_velocity, the default when these figures were
# measured (README "Lag"); evtrack's configs now use secant_velocity (motion_model.yaml).
name: lag_em_small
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
  - {name: EM2000, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM2000-age_ramp-floor0.5-offset_free, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.5}}
  - {name: EM2000-age_ramp-floor0.75-offset_free, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.75}}
  - {name: EM2000-rank_ramp-floor0.25-offset_free, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: rank_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  - {name: EM2000-rank_ramp-floor0.5-offset_free, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: rank_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.5}}
  - {name: EM3000, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM3000-age_ramp-floor0.5-offset_free, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.5}}
  - {name: EM3000-age_ramp-floor0.75-offset_free, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.75}}
  - {name: EM3000-rank_ramp-floor0.25-offset_free, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: rank_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  - {name: EM3000-rank_ramp-floor0.5-offset_free, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: rank_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.5}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0, fit_time_offset: true}
