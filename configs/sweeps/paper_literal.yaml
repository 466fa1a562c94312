# Table 1 of the paper with the literal ESVO_extension variants
# (configs/trackers/esvo/): the six trackers over every built-in sequence,
# --map gt (the literal variants never reject a frame), 10 trials each,
# mean ATE after SE3 alignment. Compare with paper.yaml (evtrack's variants).
#   evtrack sweep --config configs/sweeps/paper_literal.yaml --out results/paper_literal --jobs 2
# Reduced runs: --duration S and --trials N.
name: paper_literal
trials: 10
seed: 1
duration_s: -1          # the built-in sequences' default length (10 s)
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
  - {name: TS, config: ../trackers/esvo/ts.yaml}
  - {name: EM2000, config: ../trackers/esvo/em2000.yaml}
  - {name: EM3000, config: ../trackers/esvo/em3000.yaml}
  - {name: EM4000, config: ../trackers/esvo/em4000.yaml}
  - {name: EM5000, config: ../trackers/esvo/em5000.yaml}
  - {name: TSEM4000, config: ../trackers/esvo/tsem4000.yaml}   # lambda_th = 31
snapshot_at_s: [2.5]
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0}
