# Issue 13's goals: the windowed TS / TSEM trackers against their per-frame
# variants on the built-in 6-DoF sequences and simu_office_hover, short-term
# jitter as RPE over 0.1 s (translation), ATE after SE3 alignment.
#   evtrack sweep --config configs/sweeps/window.yaml --out results/window --jobs 2
# (README, "Sliding-window estimation"; reduced: 3 s per sequence, 2 trials.)
# Every variant runs on the lean solvers (tracker.solver: lean: the same
# steps as Ceres up to rounding, tests/solvers/window_test.cc), so that the
# time table shows the fast path. TS_window = configs/trackers/ts_window.yaml
# as shipped (white-noise acceleration fitted to the built-in 6-DoF ground
# truth, scripts/fit_white_noise_acceleration.py: 0.147 m/s^2/sqrt(Hz),
# 0.084 rad/s^2/sqrt(Hz); the window's own prediction); TS_window_odometry:
# the same with estimator.prediction: odometry (the new frame starts at the
# odometry's prediction, the behaviour before the weak-direction fix);
# TS_window_sigma1: the same with the earlier hand-chosen 1.0 / 1.0.
# Two checks of what limits the jitter cut (README): TS_window_k10, a window
# of 10 frames; TS_window_old_balance, the prior-to-data balance of the
# blurred image restored on the offset-free one (image_noise 50 x sqrt(10):
# the median lambda_min of TS's frames is 10.1x larger on the offset-free
# image, simu_office_6dof 3 s). Neither is shipped. The split of each run's
# error: scripts/window_error_decomposition.py --gt GT --frames RUN/frames.csv.
name: window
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
  - {name: TS_window, config: ../trackers/ts_window.yaml, overrides: {tracker.solver: lean}}
  - name: TS_window_odometry
    config: ../trackers/ts_window.yaml
    overrides: {tracker.solver: lean, estimator.prediction: odometry}
  - name: TS_window_sigma1
    config: ../trackers/ts_window.yaml
    overrides: {tracker.solver: lean, estimator.sigma_acc_trans: 1.0, estimator.sigma_acc_rot: 1.0}
  - name: TS_window_k10
    config: ../trackers/ts_window.yaml
    overrides: {tracker.solver: lean, estimator.window: 10}
  - name: TS_window_old_balance
    config: ../trackers/ts_window.yaml
    overrides: {tracker.solver: lean, estimator.image_noise: 158.0}
  - {name: TSEM4000, config: ../trackers/tsem4000.yaml, overrides: {tracker.solver: lean}}
  - {name: TSEM4000_window, config: ../trackers/tsem4000_window.yaml, overrides: {tracker.solver: lean}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 0.1}
