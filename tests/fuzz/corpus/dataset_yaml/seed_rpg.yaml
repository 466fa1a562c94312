# ESVO's rpg stereo bags (Zhou et al., DAVIS240C stereo rig; rpg_bin, rpg_boxes,
# rpg_desk, rpg_monitor, rpg_reader). The bags carry no camera_info, so the
# calibration is given here: the published values of esvo_core/calib/rpg/
# {left,right}.yaml (rectified f = 156.925 px, baseline 23.2327 / 156.925 =
# 0.14805 m). Ground truth: the OptiTrack pose of the stereo rig.
name: rpg
topics:
  left_events: /davis/left/events
  right_events: /davis/right/events
  groundtruth: /optitrack/davis_stereo
calibration:
  source: inline
  left:
    image_width: 240
    image_height: 180
    camera_matrix: {rows: 3, cols: 3, data: [196.639, 0, 105.064, 0, 196.733, 72.4717, 0.0, 0.0, 1.0]}
    distortion_model: plumb_bob
    distortion_coefficients: {rows: 1, cols: 4, data: [-0.336733, 0.111789, -0.00140053, -0.000459594]}
    rectification_matrix:
      rows: 3
      cols: 3
      data: [0.999791, -0.018779, -0.00802416, 0.0187767, 0.999824, -0.000360707, 0.00802952, 0.000209964, 0.999968]
    projection_matrix: {rows: 3, cols: 4, data: [156.925, 0, 108.167, 0, 0, 156.925, 78.4205, 0, 0, 0, 1, 0]}
    T_right_left:
      rows: 3
      cols: 4
      data: [0.9991089760393723, -0.04098010198963204, 0.010093821797214667, -0.1479883582369969,
             0.04098846609277917, 0.9991594254283246, -0.000623077121092687, -0.003289908601915284,
             -0.010059803423311134, 0.0010362522169301642, 0.9999488619606629, 0.0026798262366239016]
  right:
    image_width: 240
    image_height: 180
    camera_matrix: {rows: 3, cols: 3, data: [196.426, 0, 110.745, 0, 196.564, 88.1131, 0.0, 0.0, 1.0]}
    distortion_model: plumb_bob
    distortion_coefficients: {rows: 1, cols: 4, data: [-0.346294, 0.12772, -0.000272051, -0.000195801]}
    rectification_matrix:
      rows: 3
      cols: 3
      data: [0.999589, 0.0222217, -0.0181009, -0.0222166, 0.999753, 0.000486491, 0.0181073, -8.41512e-05, 0.999836]
    projection_matrix: {rows: 3, cols: 4, data: [156.925, 0, 108.167, -23.2327, 0, 156.925, 78.4205, 0, 0, 0, 1, 0]}
