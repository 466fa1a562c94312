# Issue 17's EM goal (fitted |lag| <= 3 ms wherever the EM tracker loses < 10 % of its frames):
# the event map's profile (representations.em.profile, ramp_floor) with its lag compensation,
# 10 s, 3 trials, ground-truth map (`evtrack sweep --config configs/sweeps/lag_em_goals.yaml --out
# DIR`); simu_office_hover for TSEM4000, which falls back to the EM there. 3-s EM fits are noisy
# (lag_em.yaml).
# Every variant pins tracker.motion_model: constant_velocity, the default when these figures were
# measured (README "Lag"); evtrack's configs now use secant_velocity (motion_model.yaml).
name: lag_em_goals
trials: 3
seed: 1
duration_s: 10.0
sequences:
  - simu_office_planar
  - simu_office_6dof
  - simu_office_hover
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
