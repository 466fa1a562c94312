# Which robust loss? The TS and EM4000 trackers under the six losses of
# costs/robust_loss.h, all with the same scale (50 intensity units, ESVO's
# Huber threshold).
#   evtrack sweep --config configs/sweeps/losses.yaml --out results/losses --jobs 2
name: losses
trials: 5
seed: 1
duration_s: -1
sequences:
  - simu_office_planar
  - simu_office_6dof
  - simu_checkerboard_6dof
  - simu_office_hover
variants:
  - {name: TS-none, config: ../trackers/ts.yaml, overrides: {tracker.loss: none}}
  - {name: TS-huber, config: ../trackers/ts.yaml, overrides: {tracker.loss: huber}}
  - {name: TS-cauchy, config: ../trackers/ts.yaml, overrides: {tracker.loss: cauchy}}
  - {name: TS-tukey, config: ../trackers/ts.yaml, overrides: {tracker.loss: tukey}}
  - {name: TS-softl1, config: ../trackers/ts.yaml, overrides: {tracker.loss: softl1}}
  - {name: TS-arctan, config: ../trackers/ts.yaml, overrides: {tracker.loss: arctan}}
  - {name: EM4000-none, config: ../trackers/em4000.yaml, overrides: {tracker.loss: none}}
  - {name: EM4000-huber, config: ../trackers/em4000.yaml, overrides: {tracker.loss: huber}}
  - {name: EM4000-cauchy, config: ../trackers/em4000.yaml, overrides: {tracker.loss: cauchy}}
  - {name: EM4000-tukey, config: ../trackers/em4000.yaml, overrides: {tracker.loss: tukey}}
  - {name: EM4000-softl1, config: ../trackers/em4000.yaml, overrides: {tracker.loss: softl1}}
  - {name: EM4000-arctan, config: ../trackers/em4000.yaml, overrides: {tracker.loss: arctan}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0}
