# Issue 17, EM2000 / EM3000: lag_em_small.yaml's ramp settings over 10 s, 3 trials, ground-truth map
# (`evtrack sweep --config configs/sweeps/lag_em_small_goals.yaml --out DIR`), as lag_em_goals.yaml.
# Every variant pins tracker.motion_model: constant_velocity, the default when these figures were
# measured (README "Lag"); evtrack's configs now use secant_velocity (motion_model.yaml).
name: lag_em_small_goals
trials: 3
seed: 1
duration_s: 10.0
sequences:
  - simu_office_planar
  - simu_office_6dof
  - simu_office_hover
variants:
  - {name: EM2000, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM2000-rank_ramp-floor0.5-offset_free, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: rank_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.5}}
  - {name: EM3000, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: flat, representations.em.lag_compensation: none, representations.em.ramp_floor: 0}}
  - {name: EM3000-age_ramp-floor0.5-offset_free, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.5}}
  - {name: EM3000-rank_ramp-floor0.5-offset_free, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.profile: rank_ramp, representations.em.lag_compensation: offset_free, representations.em.ramp_floor: 0.5}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0, fit_time_offset: true}
