# Issue 17's accuracy goals: the TS tracker with and without lag compensation,
# 10 s, 3 trials, ground-truth map (`evtrack sweep --config configs/sweeps/lag_goals.yaml`).
name: lag_goals
trials: 3
seed: 1
duration_s: 10.0
sequences:
  - simu_office_planar
  - simu_office_6dof
variants:
  - {name: TS, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: none}}
  - {name: TS-predict, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: predict}}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0, fit_time_offset: true}
