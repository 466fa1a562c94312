# M3ED (Chaney et al. 2023; Prophesee EVK4 stereo, 1280 x 720). PATH =
# <seq>_data.h5 with prophesee/{left,right}/{x,y,t,p} (t in microseconds,
# LZF-compressed: filter 32000, registered by evtrack on top of liblzf) and
# the calibration inside (prophesee/<side>/calib/: intrinsics,
# distortion_model, distortion_coeffs, resolution, T_to_prophesee_left),
# which is used unless this file gives one. Ground truth lives in its own
# file (<seq>_pose_gt.h5): give it as a TUM file with groundtruth.file.
name: m3ed
calibration:
  source: auto
sensor:
  width: 1280
  height: 720
