# Literal ESVO_extension (gogojjh/ESVO_extension on HKUST ESVO) variant
# 'em3000' (the event map of 3000 events): every option that has a switch is set as the original.
# File and line of each choice: README "The literal mode". evtrack's own
# variant is ../em3000.yaml; configs/sweeps/ablation.yaml switches one
# difference at a time.
name: esvo_em3000
policy:
  name: em
  lambda_mode: esvo_literal     # original's J (Sobel/8, at p_ref), max of batch minima up to the first degenerate batch
  resample_on_switch: true      # (only used by tsem)
representations:
  ts:
    decay_s: 0.03               # decay_ms: 30
    blur_kernel: 5              # kernelSize: 5 (GaussianBlur, sigma from the size)
    blur_sigma: 0.0
    polarity: both              # ignore_polarity: true
    median_filter: 3            # median_blur_kernel_size: 1 -> cv::medianBlur(.., 3)
    quantize_8bit: true         # convertTo(CV_8U); GaussianBlur on mono8
    lag_compensation: none      # the original aligns with the TS as it is (its poses lag: docs/lag.md)
  em:
    num_events: 3000
    blur_kernel: 5
    blur_sigma: 0.0
    polarity: both
    profile: flat                # every pixel that fired 255 (the original's binary event map)
    ramp_floor: 0.0
    stamp: window_middle         # cur_.t_ = (first + last event) / 2
    trigger: every_n              # solves when N new events arrived (Tracking.cpp:275)
    every_n_check: tracking_rate  # checked inside the 100 Hz loop (Tracking.cpp:243, 422): at most 100 solves/s
    quantize_8bit: true           # CV_8UC1 event map (Tracking.cpp:299), GaussianBlur on mono8
    lag_compensation: none        # the original: none
tracker:
  solver: esvo_batched          # 10 outer iterations, Eigen LM one step per batch of 300
  esvo_batch_size: 300          # BATCH_SIZE
  parameterization: cayley      # the original's increment (Cayley on T_ref_cur)
  loss: huber                   # LSnorm: Huber
  loss_scale: 50.0              # huber_threshold: 50
  loss_weighting: residual_only # fvec = sqrt(w) r, Jacobian unweighted
  sampling: bilinear_sobel      # bilinear value, Sobel/8 gradient, small-motion chain at p_ref
  point_pool: whole_map         # up to 2000 points from the whole local map
  max_points: 2000              # MAX_REGISTRATION_POINTS
  max_iterations: 10            # MAX_ITERATION
  points_per_block: 50
  autodiff: false
  linear_solver: dense_normal_cholesky
  function_tolerance: 1.0e-3    # lm.parameters.ftol
  parameter_tolerance: 1.0e-3   # lm.parameters.xtol
  initial_trust_region_radius: 1.0e4
  min_valid_points: 300         # resetRegProblem fails on a map of < BATCH_SIZE points (RegProblemSolverLM.cpp:51)
  min_inlier_fraction: 0.05
  inlier_residual: 200.0
  max_jump_m: 0.1
  max_jump_deg: 10.0
  motion_model: none            # initial guess = last pose
  reject: never                 # the original never rejects a frame
degeneracy:
  esvo_batch_size: 300
estimator:
  name: per_frame
pipeline:
  tracking_rate_hz: 100          # the grid every_n is checked on (tracking_rate_hz: 100, cfg/tracking/tracking_simu.yaml)
  map: auto
  reinit: auto
gt_map:
  event_window_s: 0.02
  rate_hz: 20
  min_points: 500
  min_depth_m: 0.05
  max_depth_m: 1000.0
  max_depth_offset_s: 0.03
  min_events_per_pixel: 1       # every pixel with an event (as evtrack's gt map; the original has a real mapper)
  pose_at: depth_frame          # every point placed with the depth frame's pose (evtrack's default; event: at its event, docs/lag.md)
