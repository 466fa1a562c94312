# Table 2 of the paper: the TSEM tracker (EM of 4000 events) with
# lambda_th in {10, 31, 100, 158, 251, 400} (ESVO units: lambda_min of
# J^T J / 255^2 over batches of 300 points), every built-in sequence,
# 10 trials, with the "count of best score" row.
#   evtrack sweep --config configs/sweeps/lambda.yaml --out results/lambda --jobs 2
name: lambda
trials: 10
seed: 1
duration_s: -1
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
  - {name: TSEM4000, config: ../trackers/tsem4000.yaml}
lambda_th: [10, 31, 100, 158, 251, 400]
lambda_key: policy.lambda_threshold
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0}
