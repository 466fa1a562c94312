# ESVO's simulated stereo bags (simu_office_planar, simu_poster_planar, ...;
# also the built-in sequences of this project, whose folders carry the same rig
# in calib.yaml). An ideal, already rectified pinhole pair: 346 x 260,
# f = 200 px, cx = 173, cy = 130, baseline 0.15 m, no distortion.
name: simu
topics:
  left_events: /davis/left/events
  right_events: /davis/right/events
  groundtruth: ""          # the first PoseStamped / Odometry topic of the bag
calibration:
  source: inline
  left:
    image_width: 346
    image_height: 260
    camera_matrix: {rows: 3, cols: 3, data: [200, 0, 173, 0, 200, 130, 0, 0, 1]}
    distortion_model: plumb_bob
    distortion_coefficients: {rows: 1, cols: 4, data: [0, 0, 0, 0]}
    rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
    projection_matrix: {rows: 3, cols: 4, data: [200, 0, 173, 0, 0, 200, 130, 0, 0, 0, 1, 0]}
    T_right_left: {rows: 3, cols: 4, data: [1, 0, 0, -0.15, 0, 1, 0, 0, 0, 0, 1, 0]}
  right:
    image_width: 346
    image_height: 260
    camera_matrix: {rows: 3, cols: 3, data: [200, 0, 173, 0, 200, 130, 0, 0, 1]}
    distortion_model: plumb_bob
    distortion_coefficients: {rows: 1, cols: 4, data: [0, 0, 0, 0]}
    rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
    projection_matrix: {rows: 3, cols: 4, data: [200, 0, 173, -30, 0, 200, 130, 0, 0, 0, 1, 0]}
