# TUM-VIE (Klenk et al. 2021; Prophesee Gen4 stereo, 1280 x 720, equidistant
# lenses). PATH = <seq>-events_left.h5 (events/{x,y,p,t}, t in microseconds,
# ms_to_idx, no t_offset); the right file is the same name with 'right'.
# Calibration: Basalt's camera-calibration JSON (cameras 2 and 3 are the
# event cameras, kb4 = equidistant / Kannala-Brandt): the only
# camera-calibration*.json next to the file or in its parent folder is used;
# where both calibrationA and calibrationB lie there, name the one of the
# sequence here, e.g.
#   calibration: {source: file, file: /data/tumvie/camera-calibrationA.json}
# Ground truth (mocap): a TUM file (t tx ty tz qx qy qz qw, seconds on the
# events' clock) with groundtruth.file; T_gt_leftcam maps the mocap body to
# the left event camera.
name: tumvie
calibration:
  source: auto
sensor:
  width: 1280
  height: 720
