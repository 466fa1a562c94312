# Issue 17's EM goal (fitted |lag| <= 3 ms wherever the EM tracker loses < 10 % of its frames):
# the event map's profile (representations.em.profile) with its lag compensation, 10 s, 3 trials,
# ground-truth map (`evtrack sweep --config configs/sweeps/lag_em_goals.yaml --out DIR`); 3-s,
# 1-trial EM fits are noisy (lag_em.yaml).
name: lag_em_goals
trials: 3
seed: 1
duration_s: 10.0
sequences:
  - simu_office_planar
  - simu_office_6dof
variants:
  - {name: EM4000, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: flat, representations.em.lag_compensation: none}}
  - {name: EM4000-predict_age, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: flat, representations.em.lag_compensation: predict_age}}
  - {name: EM4000-age_ramp, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: age_ramp, representations.em.lag_compensation: none}}
  - {name: EM4000-age_ramp-offset_free_predict_age, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free_predict_age}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0, fit_time_offset: true}
