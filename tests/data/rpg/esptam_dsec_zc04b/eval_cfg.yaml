align_type: se3
align_num_frames: -1
