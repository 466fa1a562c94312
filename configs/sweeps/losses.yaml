# Which robust loss? The TS and EM4000 trackers under the six losses of
# costs/robust_loss.h at scale 50 (intensity units, ESVO's Huber threshold),
# and the TS tracker at scales 25 and 100. Reduced (README): --duration 3
# --trials 2.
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
  # a few scales (intensity units) for the TS tracker; "none" has no scale
  - {name: TS-huber-25, config: ../trackers/ts.yaml, overrides: {tracker.loss: huber, tracker.loss_scale: 25}}
  - {name: TS-huber-100, config: ../trackers/ts.yaml, overrides: {tracker.loss: huber, tracker.loss_scale: 100}}
  - {name: TS-cauchy-25, config: ../trackers/ts.yaml, overrides: {tracker.loss: cauchy, tracker.loss_scale: 25}}
  - {name: TS-cauchy-100, config: ../trackers/ts.yaml, overrides: {tracker.loss: cauchy, tracker.loss_scale: 100}}
  - {name: TS-tukey-25, config: ../trackers/ts.yaml, overrides: {tracker.loss: tukey, tracker.loss_scale: 25}}
  - {name: TS-tukey-100, config: ../trackers/ts.yaml, overrides: {tracker.loss: tukey, tracker.loss_scale: 100}}
  - {name: TS-softl1-25, config: ../trackers/ts.yaml, overrides: {tracker.loss: softl1, tracker.loss_scale: 25}}
  - {name: TS-softl1-100, config: ../trackers/ts.yaml, overrides: {tracker.loss: softl1, tracker.loss_scale: 100}}
  - {name: TS-arctan-25, config: ../trackers/ts.yaml, overrides: {tracker.loss: arctan, tracker.loss_scale: 25}}
  - {name: TS-arctan-100, config: ../trackers/ts.yaml, overrides: {tracker.loss: arctan, tracker.loss_scale: 100}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0}
