# Issue 17, the EM part: the event map's profile (representations.em.profile: flat | age_ramp |
# rank_ramp, ramp_floor; representations/event_map.h, docs/lag.md) with its lag compensation, on
# every built-in sequence with the ground-truth map. table_ate.md's "Lag [ms]" table is the fitted
# time offset of each cell. Reduced: 3 s, 3 trials (1-trial EM fits are noisy)
# (`evtrack sweep --config configs/sweeps/lag_em.yaml --out DIR`; the built-in sequences have
# ground-truth depth, so the runs use --map gt); the 10-s runs are lag_em_goals.yaml. Every variant
# sets the EM's keys it compares, so it does not depend on the trackers' defaults.
# Every variant pins tracker.motion_model: constant_velocity, the default when these figures were
# measured (README "Lag"); evtrack's configs now use secant_velocity (motion_model.yaml).
name: lag_em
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
  # Per window size: the flat EM (the paper's), the age ramp down to ~0 and down to 0.25, offset-free.
  - {name: EM2000, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM2000-age_ramp-floor0-offset_free, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0}}
  - {name: EM2000-age_ramp-floor0.25-offset_free, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  - {name: EM3000, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM3000-age_ramp-floor0-offset_free, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0}}
  - {name: EM3000-age_ramp-floor0.25-offset_free, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  - {name: EM4000, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM4000-age_ramp-floor0-offset_free, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0}}
  - {name: EM4000-age_ramp-floor0.25-offset_free, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  - {name: EM5000, config: ../trackers/em5000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM5000-age_ramp-floor0-offset_free, config: ../trackers/em5000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0}}
  - {name: EM5000-age_ramp-floor0.25-offset_free, config: ../trackers/em5000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  # EM4000: the flat EM with predict_age, the blurred ramp alone, the ramp with predict_age, by rank.
  - {name: EM4000-predict_age, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: predict_age, representations.em.ramp_floor: 0}}
  - {name: EM4000-age_ramp-floor0.25, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: none, representations.em.ramp_floor: 0.25}}
  - {name: EM4000-age_ramp-floor0.25-offset_free_predict_age, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free_predict_age, representations.em.ramp_floor: 0.25}}
  - {name: EM4000-rank_ramp-floor0.25-offset_free, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: rank_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
  # TSEM4000 (its TS: offset_free_predict_age, the default) with the flat and the age-ramped EM.
  - {name: TSEM4000-em_flat, config: ../trackers/tsem4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: TSEM4000-em_age_ramp-floor0.25-offset_free, config: ../trackers/tsem4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.25}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0, fit_time_offset: true}
