# Issue 13's sweep (window.yaml) against the per-frame motion model before
# 46408ab: TS and TS_window with tracker.motion_model: constant_velocity (the
# newest step repeated) beside the shipped secant_velocity (the secant over
# the last 8 poses, 70 ms), same sequences, trials and seeds as window.yaml.
#   evtrack sweep --config configs/sweeps/window_motion_model.yaml --out results/window_mm --jobs 2 --noplots
# (README, "Sliding-window estimation": the secant and the window's
# weak-direction feedback.) TS_window takes the new frame from its own
# prediction (prediction: window), so the motion model reaches it only through
# the odometry's prediction, at which the map points are sampled and the lag
# compensation is taken, and the frames before the window is full;
# TS_window_odometry (prediction: odometry) starts the new frame there. TS_window_k10_odometry: the one extra idea for the jitter goal with
# the secant (a 10-frame window started at the odometry's secant prediction).
name: window_motion_model
trials: 2
seed: 1
duration_s: 3.0
sequences:
  - simu_office_6dof
  - simu_poster_6dof
  - simu_checkerboard_6dof
  - simu_boxes_6dof
  - simu_office_hover
variants:
  - {name: TS, config: ../trackers/ts.yaml, overrides: {tracker.solver: lean}}
  - name: TS_cv
    config: ../trackers/ts.yaml
    overrides: {tracker.solver: lean, tracker.motion_model: constant_velocity}
  - name: TS_window_cv
    config: ../trackers/ts_window.yaml
    overrides: {tracker.solver: lean, tracker.motion_model: constant_velocity}
  - name: TS_window_odometry_cv
    config: ../trackers/ts_window.yaml
    overrides: {tracker.solver: lean, estimator.prediction: odometry, tracker.motion_model: constant_velocity}
  - name: TS_window_k10_odometry
    config: ../trackers/ts_window.yaml
    overrides: {tracker.solver: lean, estimator.window: 10, estimator.prediction: odometry}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 0.1}
