# TSEM4000 with evtrack's default TS image since issue 17
# (representations.ts.lag_compensation: offset_free_predict_age since issue
# 17's second round, offset_free_predict before it; the offset-free image's
# sharper ridges give a lambda about ten times the plain image's during the
# hover),
# at the paper's lambda_th = 31 and at larger thresholds; 3 s, 2 trials.
# README "Results on the built-in sequences".
#   evtrack sweep --config configs/sweeps/lambda_offset_free.yaml --out results/lambda_offset_free --jobs 2
name: lambda_offset_free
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
  - {name: TSEM4000, config: ../trackers/tsem4000.yaml}
lambda_th: [31, 251, 631, 1000, 1585, 2512]
lambda_key: policy.lambda_threshold
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0}
