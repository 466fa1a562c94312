image_width: 240
image_height: 180
camera_matrix: {rows: 3, cols: 3, data: [196, 0, 105, 0, 196, 72, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 4, data: [-0.3, 0.1, 0, 0]}
rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
projection_matrix: {rows: 3, cols: 4, data: [150, 0, 108, 0, 0, 150, 78, 0, 0, 0, 1, 0]}
