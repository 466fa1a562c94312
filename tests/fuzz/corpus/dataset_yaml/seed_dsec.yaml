# DSEC (Prophesee Gen3.1 stereo, 640 x 480). PATH = events/left/events.h5 of a
# sequence; the right file is found by replacing 'left' with 'right'. The
# calibration is the sequence's own cam_to_cam.yaml (cam0 = left, cam3 = right
# event camera, camRect0 + R_rect0/R_rect3 as the rectification), found next
# to the file, in ../calibration/, ../../calibration/ or the download layout's
# ../<seq>_calibration/ - or given here with calibration.file. For reference,
# ESVO's zurich_city_04_a: rectified f = 534.094 px, baseline ~0.60 m. DSEC
# has no 6-DoF ground truth for most sequences: give a TUM file with
# groundtruth.file if you have one.
name: dsec
calibration:
  source: auto
  format: dsec
  file: ""
sensor:
  width: 640
  height: 480
dsec:
  right_events: ""
