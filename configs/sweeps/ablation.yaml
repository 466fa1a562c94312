# What each deviation from the original does (issue 12): the literal
# ESVO_extension variants (configs/trackers/esvo/) and, one at a time, each
# difference switched to evtrack's choice. Numbers in the name refer to the
# list in README "The literal ESVO_extension mode". --map gt (ground-truth
# map; the literal variants never reject a frame, evtrack's restart from
# ground truth after a lost frame). Lambda statistics per run come from
# frames.csv (scripts/lambda_stats).
#   evtrack sweep --config configs/sweeps/ablation.yaml --out results/ablation --jobs 2
# Reduced (README): --duration 3 --trials 2.
name: ablation
trials: 2
seed: 1
duration_s: -1
sequences:               # every built-in sequence (evtrack simulate --help)
  - simu_office_planar
  - simu_poster_planar
  - simu_checkerboard_planar
  - simu_office_6dof
  - simu_poster_6dof
  - simu_checkerboard_6dof
  - simu_office_hover
  - simu_boxes_6dof
variants:
  # --- on the literal TS tracker
  - {name: L-TS, config: ../trackers/esvo/ts.yaml}
  - name: 1+2+3-ceres-solver
    config: ../trackers/esvo/ts.yaml
    overrides: {tracker.solver: ceres, tracker.sampling: bicubic, tracker.loss_weighting: ceres,
                tracker.parameter_tolerance: 1.0e-6}
  - {name: 2-weighting-ceres, config: ../trackers/esvo/ts.yaml, overrides: {tracker.loss_weighting: ceres}}
  - {name: 3-sampling-bicubic, config: ../trackers/esvo/ts.yaml, overrides: {tracker.sampling: bicubic}}
  - {name: 4-pool-visible, config: ../trackers/esvo/ts.yaml, overrides: {tracker.point_pool: visible}}
  - {name: 5-no-median, config: ../trackers/esvo/ts.yaml, overrides: {representations.ts.median_filter: 0}}
  - {name: 5-float-ts, config: ../trackers/esvo/ts.yaml, overrides: {representations.ts.quantize_8bit: false}}
  - {name: 5-100hz, config: ../trackers/esvo/ts.yaml, overrides: {pipeline.tracking_rate_hz: 100}}
  - {name: 8-const-velocity, config: ../trackers/esvo/ts.yaml, overrides: {tracker.motion_model: constant_velocity}}
  - {name: 8-secant-velocity, config: ../trackers/esvo/ts.yaml, overrides: {tracker.motion_model: secant_velocity}}
  - {name: 9-reject, config: ../trackers/esvo/ts.yaml, overrides: {tracker.reject: evtrack}}
  - {name: 10-gt-map-2ev, config: ../trackers/esvo/ts.yaml, overrides: {gt_map.min_events_per_pixel: 2}}
  - {name: evtrack-TS, config: ../trackers/ts.yaml}
  # issue 17: lag compensation (docs/lag.md), on evtrack's TS
  - {name: lag-ts-predict, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: predict}}
  - {name: lag-ts-warp, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: warp}}
  - {name: lag-ts-warp_point, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: warp_point}}
  - {name: lag-ts-offset_free, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: offset_free}}
  - {name: lag-ts-offset_free_predict, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: offset_free_predict}}
  - {name: lag-ts-predict_age, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: predict_age}}
  - {name: lag-ts-offset_free_predict_age, config: ../trackers/ts.yaml, overrides: {representations.ts.lag_compensation: offset_free_predict_age}}
  - {name: lag-ts-gt-map-depth-frame, config: ../trackers/ts.yaml, overrides: {gt_map.pose_at: depth_frame}}
  # the motion model (solvers/vo/motion_model.h; evtrack's default: secant_velocity), on evtrack's TS and EM4000
  - {name: motion-ts-constant_velocity, config: ../trackers/ts.yaml, overrides: {tracker.motion_model: constant_velocity}}
  - {name: motion-em-constant_velocity, config: ../trackers/em4000.yaml, overrides: {tracker.motion_model: constant_velocity}}
  # --- on the literal EM4000 tracker
  - {name: L-EM4000, config: ../trackers/esvo/em4000.yaml}
  - name: 6-em-at-rate
    config: ../trackers/esvo/em4000.yaml
    overrides: {representations.em.trigger: rate, representations.em.stamp: frame}
  - {name: 6-em-stamp-frame, config: ../trackers/esvo/em4000.yaml, overrides: {representations.em.stamp: frame}}
  - {name: 6-em-uncapped, config: ../trackers/esvo/em4000.yaml, overrides: {representations.em.every_n_check: event}}
  - {name: 6-float-em, config: ../trackers/esvo/em4000.yaml, overrides: {representations.em.quantize_8bit: false}}
  - {name: evtrack-EM4000, config: ../trackers/em4000.yaml}
  # issue 17: lag compensation on evtrack's EM4000
  - {name: lag-em-predict, config: ../trackers/em4000.yaml, overrides: {representations.em.lag_compensation: predict}}
  - {name: lag-em-warp, config: ../trackers/em4000.yaml, overrides: {representations.em.lag_compensation: warp}}
  - {name: lag-em-predict_age, config: ../trackers/em4000.yaml, overrides: {representations.em.lag_compensation: predict_age}}
  # issue 17: the EM's profile (representations.em.profile, ramp_floor; evtrack's EM4000 default:
  # age_ramp, ramp_floor 0.25, lag_compensation offset_free)
  - {name: lag-em-flat, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: flat, representations.em.ramp_floor: 0, representations.em.lag_compensation: none}}
  - {name: lag-em-age_ramp-blurred, config: ../trackers/em4000.yaml, overrides: {representations.em.lag_compensation: none}}
  - {name: lag-em-age_ramp-floor0, config: ../trackers/em4000.yaml, overrides: {representations.em.ramp_floor: 0}}
  - {name: lag-em-rank_ramp, config: ../trackers/em4000.yaml, overrides: {representations.em.profile: rank_ramp}}
  - {name: lag-em-age_ramp-offset_free_predict_age, config: ../trackers/em4000.yaml, overrides: {representations.em.lag_compensation: offset_free_predict_age}}
  # --- on the literal TSEM4000 tracker (lambda_th = 31)
  - {name: L-TSEM4000, config: ../trackers/esvo/tsem4000.yaml}
  - {name: 4-lambda-esvo, config: ../trackers/esvo/tsem4000.yaml, overrides: {policy.lambda_mode: esvo}}
  - {name: 7-reuse-sample, config: ../trackers/esvo/tsem4000.yaml, overrides: {policy.resample_on_switch: false}}
  - {name: evtrack-TSEM4000, config: ../trackers/tsem4000.yaml}
failed_lost_fraction: 0.1
eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0}
