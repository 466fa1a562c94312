# scripts/demo: the six variants over the built-in sequences at reduced length
# (3 s each), 2 trials: 96 runs, a few minutes on 2 cores. The matrix is
# configs/sweeps/paper.yaml run with --duration 3 --trials 2 (same runs).
name: demo
trials: 2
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
  - {name: TS, config: ../trackers/ts.yaml}
  - {name: EM2000, config: ../trackers/em2000.yaml}
  - {name: EM3000, config: ../trackers/em3000.yaml}
  - {name: EM4000, config: ../trackers/em4000.yaml}
  - {name: EM5000, config: ../trackers/em5000.yaml}
  - {name: TSEM4000, config: ../trackers/tsem4000.yaml}
snapshot_at_s: [2.5]
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0}
