# Issue 17's accuracy goals: the TS tracker with and without lag compensation,
# 10 s, 3 trials, ground-truth map (`evtrack sweep --config configs/sweeps/lag_goals.yaml`).
# The ground-truth map is placed with the pose at each pixel's event
# (gt_map.pose_at: event, the default of ts.yaml); "-dfmap": with the depth
# frame's pose (depth_frame, the earlier default, which lags the map itself).
# Every variant pins tracker.motion_model: constant_velocity, the default when these figures were
# measured (README "Lag"); evtrack's configs now use secant_velocity (motion_model.yaml).
name: lag_goals
trials: 3
seed: 1
duration_s: 10.0
sequences:
  - simu_office_planar
  - simu_office_6dof
variants:
  - {name: TS, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: none}}
  - {name: TS-predict, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: predict}}
  - {name: TS-offset_free, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free}}
  - {name: TS-offset_free_predict, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free_predict}}
  - {name: TS-offset_free_predict_age, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free_predict_age}}
  # The earlier map (gt_map.pose_at: depth_frame) with the earlier default and the plain TS.
  - {name: TS-dfmap, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: none, gt_map.pose_at: depth_frame}}
  - {name: TS-offset_free_predict-dfmap, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity, representations.ts.lag_compensation: offset_free_predict, gt_map.pose_at: depth_frame}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0, fit_time_offset: true}
