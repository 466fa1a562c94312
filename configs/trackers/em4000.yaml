# Tracker variant 'em4000' (always the event map of 4000 events). Every key is listed; see solvers/tracker_config.h.
name: em4000
policy:
  name: em              # ts | em | tsem
  lambda_mode: esvo     # lambda reported (and thresholded) in ESVO's units | canonical | esvo_literal
  resample_on_switch: false  # true: a new point sample for the EM frame (the original's TSEM)
representations:
  ts:
    decay_s: 0.03       # paper / ESVO: 30 ms
    blur_kernel: 5      # 5x5 Gaussian on the negative image
    blur_sigma: 0.0     # from the kernel size (binomial 1 4 6 4 1)
    polarity: both
    median_filter: 0
    quantize_8bit: false  # true: the original's 8-bit images
    lag_compensation: none  # none | predict | warp | warp_point | offset_free | offset_free_predict | predict_age | offset_free_predict_age (docs/lag.md)
  em:
    num_events: 4000      # N latest left events
    blur_kernel: 5
    blur_sigma: 0.0
    polarity: both
    stamp: frame        # pose stamped at the frame time
    profile: age_ramp # flat (every pixel that fired 255: the paper's EM) | age_ramp (by the age of its newest event: 255 at the newest, 255 ramp_floor at the window's oldest) | rank_ramp (the same by event index); representations/event_map.h, docs/lag.md (age_ramp, ramp_floor 0.25, offset_free chosen by the numbers: README "Lag")
    ramp_floor: 0.25  # [0, 1): with a ramp, the oldest pixel holds 255 ramp_floor (0 with flat)
    trigger: rate       # built at the tracking rate
    every_n_check: event  # with every_n: event (at the N-th new event) | tracking_rate (the original: at most 100/s)
    quantize_8bit: false  # true: the original's 8-bit blurred EM
    lag_compensation: offset_free  # none | predict | warp | warp_point | predict_age (needs stamp: frame); with a ramp profile also offset_free | offset_free_predict | offset_free_predict_age
tracker:
  solver: ceres               # ceres (the reference) | lean (the same LM on the 6x6 normal equations: fast)
                              # | esvo_batched (ESVO's scheme: one step per batch); solvers/lean_solver.h
  esvo_batch_size: 300        # points per step of esvo_batched (ESVO: 300)
  parameterization: cayley    # se3 | so3xr3 | euler | cayley (ESVO's)
  loss: huber                 # none | huber | cauchy | tukey | softl1 | arctan
  loss_scale: 50.0            # intensity units (ESVO: Huber 50)
  max_points: 2000            # M
  max_iterations: 10          # K
  points_per_block: 50
  autodiff: false
  linear_solver: dense_normal_cholesky   # | dense_qr
  function_tolerance: 1.0e-3
  parameter_tolerance: 1.0e-6
  initial_trust_region_radius: 1.0e4
  min_valid_points: 100
  min_inlier_fraction: 0.05
  inlier_residual: 200.0
  max_jump_m: 0.1
  max_jump_deg: 10.0
  motion_model: secant_velocity     # none (last pose, as ESVO) | constant_velocity (the last step again) | secant_velocity (the secant over the last 8 poses, 70 ms: damps the runaway of a weak solve; README "Motion model")
  loss_weighting: ceres       # ceres | residual_only (the original; esvo_batched only)
  sampling: bicubic           # bicubic | bilinear_sobel (the original; esvo_batched only)
  point_pool: visible         # visible | whole_map (the original)
  reject: evtrack             # evtrack (jump, inliers) | never (the original)
degeneracy:
  esvo_batch_size: 300
estimator:
  name: per_frame       # solvers/vo/estimator.h: per_frame (one problem per frame)
pipeline:
  tracking_rate_hz: 100
  map: auto             # auto (gt if the input has ground-truth depth, else stereo) | gt | stereo
  reinit: auto          # after a loss: auto (gt with --map gt, else map) | gt | map
gt_map:
  event_window_s: 0.02
  rate_hz: 20
  min_points: 500
  min_depth_m: 0.05
  max_depth_m: 1000.0
  max_depth_offset_s: 0.03
  min_events_per_pixel: 1
  pose_at: event        # event (each pixel at the pose of its latest event: the truthful map; chosen by the numbers: README "Lag") | depth_frame (at the depth frame's pose, ESVO's; lags the map)
