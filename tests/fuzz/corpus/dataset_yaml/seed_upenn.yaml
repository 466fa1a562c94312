# ESVO's bags of MVSEC indoor_flying (UPenn, DAVIS346 stereo, equidistant
# lenses). Calibration: the published values of esvo_core/calib/upenn/
# {left,right}.yaml (rectified f = 199.653 px, baseline 19.9418 / 199.653 =
# 0.09988 m); used instead of the bags' camera_info so that rectification is
# exactly ESVO's. Ground truth: /davis/left/pose (PoseStamped).
name: upenn
topics:
  left_events: /davis/left/events
  right_events: /davis/right/events
  groundtruth: /davis/left/pose
calibration:
  source: inline
  left:
    image_width: 346
    image_height: 260
    camera_matrix: {rows: 3, cols: 3, data: [226.38018519795807, 0.0, 173.6470807871759, 0.0, 226.15002947047415, 133.73271487507847, 0, 0, 1]}
    distortion_model: equidistant
    distortion_coefficients: {rows: 1, cols: 4, data: [-0.048031442223833355, 0.011330957517194437, -0.055378166304281135, 0.021500973881459395]}
    rectification_matrix:
      rows: 3
      cols: 3
      data: [0.999877311526236, 0.015019439766575743, -0.004447282784398257,
             -0.014996983873604017, 0.9998748347535599, 0.005040367172759556,
             0.004522429630305261, -0.004973052949604937, 0.9999774079320989]
    projection_matrix:
      rows: 3
      cols: 4
      data: [199.6530123165822, 0.0, 177.43276376280926, 0.0,
             0.0, 199.6530123165822, 126.81215684365904, 0.0,
             0.0, 0.0, 1.0, 0.0]
    T_right_left:
      rows: 3
      cols: 4
      data: [0.9999285439274112, 0.011088072985503046, -0.004467849222081981, -0.09988137641750752,
             -0.011042817783611191, 0.9998887260774646, 0.01002953830336461, -0.0003927067773089277,
             0.004578560319692358, -0.009979483987103495, 0.9999397215256256, 1.8880107752680777e-06]
  right:
    image_width: 346
    image_height: 260
    camera_matrix: {rows: 3, cols: 3, data: [226.0181418548734, 0, 174.5433576736815, 0, 225.7869434267677, 124.21627572590607, 0, 0, 1]}
    distortion_model: equidistant
    distortion_coefficients: {rows: 1, cols: 4, data: [-0.04846669832871334, 0.010092844338123635, -0.04293073765014637, 0.005194706897326005]}
    rectification_matrix:
      rows: 3
      cols: 3
      data: [0.9999922706537476, 0.003931701344419404, -1.890238450965101e-05,
             -0.003931746704476347, 0.9999797362744968, -0.005006836150689904,
             -7.83382948021244e-07, 0.0050068717705076754, 0.9999874655386736]
    projection_matrix:
      rows: 3
      cols: 4
      data: [199.6530123165822, 0.0, 177.43276376280926, -19.941771812941038,
             0.0, 199.6530123165822, 126.81215684365904, 0.0,
             0.0, 0.0, 1.0, 0.0]
