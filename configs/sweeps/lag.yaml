# Issue 17: the lag-compensation options (representations.{ts,em}.lag_compensation,
# representations/lag_model.h) against each other and against none, on the
# built-in sequences with the ground-truth map. table_ate.md's "Lag [ms]" table
# is the fitted time offset of each cell (eval.fit_time_offset).
# Reduced: 3 s, 1 trial (`evtrack sweep --config configs/sweeps/lag.yaml --out DIR`; the built-in
# sequences have ground-truth depth, so the runs use --map gt);
# the goal runs (10 s, 3 trials) are lag_goals.yaml. The EM and TSEM variants here use the flat EM
# (representations.em.profile: flat, the paper's, pinned); the age-ramped EM and its offset-free
# image are compared in lag_em.yaml and lag_em_goals.yaml.
# Every variant pins tracker.motion_model: constant_velocity, the default when these figures were
# measured (README "Lag"); evtrack's configs now use secant_velocity (motion_model.yaml).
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
  - {name: TS, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: none}}
  - {name: TS-predict, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: predict}}
  - {name: TS-warp, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: warp}}
  - {name: TS-warp_point, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: warp_point}}
  - {name: TS-predict_age, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: predict_age}}
  - {name: TS-offset_free, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free}}
  - {name: TS-offset_free_predict, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free_predict}}
  - {name: TS-offset_free_predict_age, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free_predict_age}}
  - {name: EM2000, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: none, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  - {name: EM2000-predict_age, config: ../trackers/em2000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: predict_age, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  - {name: EM3000, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: none, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  - {name: EM3000-predict_age, config: ../trackers/em3000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: predict_age, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  - {name: EM4000, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: none, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  - {name: EM4000-predict, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: predict, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  - {name: EM4000-warp, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: warp, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  - {name: EM4000-predict_age, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: predict_age, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  - {name: EM4000-window_middle, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: none, representations.em.stamp: window_middle, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  - {name: EM5000, config: ../trackers/em5000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: none, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  - {name: EM5000-predict_age, config: ../trackers/em5000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: predict_age, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  - {name: TSEM4000, config: ../trackers/tsem4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: none, representations.em.profile: flat, representations.em.ramp_floor: 0, representations.em.lag_compensation: none}}
  - {name: TSEM4000-offset_free, config: ../trackers/tsem4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free, representations.em.profile: flat, representations.em.ramp_floor: 0, representations.em.lag_compensation: none}}
  - {name: TSEM4000-offset_free_predict, config: ../trackers/tsem4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free_predict, representations.em.profile: flat, representations.em.ramp_floor: 0, representations.em.lag_compensation: none}}
  - {name: TSEM4000-offset_free_predict_age, config: ../trackers/tsem4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free_predict_age, representations.em.profile: flat, representations.em.ramp_floor: 0, representations.em.lag_compensation: none}}
  - {name: TSEM4000-offset_free_predict_age-em_predict_age, config: ../trackers/tsem4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free_predict_age, representations.em.lag_compensation: predict_age, representations.em.profile: flat, representations.em.ramp_floor: 0}}
  # "-dfmap": the ground-truth map placed with the depth frame's pose
  # (gt_map.pose_at: depth_frame, the earlier default; event is the default).
  - {name: TS-offset_free_predict-dfmap, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free_predict, gt_map.pose_at: depth_frame}}
  - {name: TS-offset_free_predict_age-dfmap, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free_predict_age, gt_map.pose_at: depth_frame}}
  - {name: EM4000-dfmap, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity, representations.em.lag_compensation: none, gt_map.pose_at: depth_frame, representations.em.profile: flat, representations.em.ramp_floor: 0}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0, fit_time_offset: true}
