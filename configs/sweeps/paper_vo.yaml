# Table 1 of the paper with the full system: the six tracker variants over
# every built-in sequence with ESVO's stereo mapper (`--map stereo`: the map
# is built from the tracked poses, ground truth only fixes the first pose),
# 5 trials each (trial k: tracker --seed 1 + k), mean ATE after SE3 alignment
# (rpg's association, max-dt 0.02 s). Compare with paper.yaml (`--map gt`,
# the tracking-only study).
#   evtrack sweep --config configs/sweeps/paper_vo.yaml --out results/paper_vo --jobs 2
# Reduced runs: --duration S (built-in sequence length) and --trials N.
name: paper_vo
trials: 5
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
  - {name: TS, config: ../trackers/ts.yaml, overrides: {pipeline.map: stereo}}
  - {name: EM2000, config: ../trackers/em2000.yaml, overrides: {pipeline.map: stereo}}
  - {name: EM3000, config: ../trackers/em3000.yaml, overrides: {pipeline.map: stereo}}
  - {name: EM4000, config: ../trackers/em4000.yaml, overrides: {pipeline.map: stereo}}
  - {name: EM5000, config: ../trackers/em5000.yaml, overrides: {pipeline.map: stereo}}
  - {name: TSEM4000, config: ../trackers/tsem4000.yaml, overrides: {pipeline.map: stereo}}   # lambda_th = 31
snapshot_at_s: [2.5]
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0}
