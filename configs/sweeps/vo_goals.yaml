# The full system's accuracy goals (issue: ESVO's stereo mapper): the TS
# variant with ESVO's mapper (`--map stereo`, ground truth only fixes the
# first pose) on simu_office_planar (goal ATE <= 2 cm) and simu_office_6dof
# (<= 5 cm), 10 s each, mean of 5 trials (trial k: tracker --seed 1 + k).
#   evtrack sweep --config configs/sweeps/vo_goals.yaml --out results/vo_goals --jobs 2
name: vo_goals
trials: 5
seed: 1
duration_s: -1          # the built-in sequences' default length (10 s)
sequences:
  - simu_office_planar
  - simu_office_6dof
variants:
  - {name: TS, config: ../trackers/ts.yaml, overrides: {pipeline.map: stereo}}
  # evtrack's loss handling (mapper.on_loss keep_map, a widened SGBM window; README, Stereo VO)
  - {name: TS-keepmap, config: ../trackers/ts.yaml, overrides: {pipeline.map: stereo, mapper.on_loss: keep_map, mapper.init_event_window_max_s: 0.01}}
snapshot_at_s: [2.5]
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0}
