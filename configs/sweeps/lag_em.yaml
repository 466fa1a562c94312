# Issue 17, the EM part: the event map's profile (representations.em.profile:
# flat | age_ramp | rank_ramp, representations/event_map.h) with its lag
# compensation, on every built-in sequence with the ground-truth map.
# table_ate.md's "Lag [ms]" table is the fitted time offset of each cell.
# Reduced: 3 s, 1 trial (`evtrack sweep --config configs/sweeps/lag_em.yaml --out DIR`; the built-in
# sequences have ground-truth depth, so the runs use --map gt); the 10-s, 3-trial runs are
# lag_em_goals.yaml. The flat EM's columns are those of lag.yaml.
name: lag_em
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
  - {name: EM4000, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: flat, representations.em.lag_compensation: none}}
  - {name: EM4000-predict_age, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: flat, representations.em.lag_compensation: predict_age}}
  - {name: EM4000-age_ramp, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: age_ramp, representations.em.lag_compensation: none}}
  - {name: EM4000-age_ramp-predict_age, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: age_ramp, representations.em.lag_compensation: predict_age}}
  - {name: EM4000-age_ramp-offset_free, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free}}
  - {name: EM4000-age_ramp-offset_free_predict_age, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: age_ramp, representations.em.lag_compensation: offset_free_predict_age}}
  - {name: EM4000-rank_ramp, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: rank_ramp, representations.em.lag_compensation: none}}
  - {name: EM4000-rank_ramp-offset_free_predict_age, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: rank_ramp, representations.em.lag_compensation: offset_free_predict_age}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0, fit_time_offset: true}
