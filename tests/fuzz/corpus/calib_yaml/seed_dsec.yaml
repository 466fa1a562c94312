intrinsics:
  cam0: {camera_matrix: [553.469, 553.399, 346.653, 216.521], distortion_coeffs: [-0.09, 0.19, 0.0, 0.002], distortion_model: plumb_bob, resolution: [640, 480]}
  cam3: {camera_matrix: [552.1, 551.4, 314.1, 240.6], distortion_coeffs: [-0.09, 0.2, 0.0, 0.0], distortion_model: plumb_bob, resolution: [640, 480]}
  camRect0: {camera_matrix: [534.094, 534.094, 335.446, 223.233], resolution: [640, 480]}
extrinsics:
  T_10: [[1, 0, 0, -0.05], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
  T_21: [[1, 0, 0, -0.5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
  T_32: [[1, 0, 0, -0.05], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
  R_rect0: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
  R_rect3: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
