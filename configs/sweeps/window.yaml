# Issue 13's goals: the windowed TS / TSEM trackers against their per-frame
# variants on the built-in 6-DoF sequences and simu_office_hover, short-term
# jitter as RPE over 0.1 s (translation), ATE after SE3 alignment.
#   evtrack sweep --config configs/sweeps/window.yaml --out results/window --jobs 2
# (README, "Sliding-window estimation"; reduced: 3 s per sequence, 2 trials.)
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
  - {name: TS, config: ../trackers/ts.yaml}
  - {name: TS_window, config: ../trackers/ts_window.yaml}
  - {name: TSEM4000, config: ../trackers/tsem4000.yaml}
  - {name: TSEM4000_window, config: ../trackers/tsem4000_window.yaml}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 0.1}
