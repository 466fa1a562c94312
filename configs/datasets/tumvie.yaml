# TUM-VIE (Klenk et al. 2021; Prophesee Gen4 stereo, 1280 x 720, equidistant
# lenses). PATH = <seq>-events_left.h5 (events/{x,y,p,t}, t in microseconds,
# ms_to_idx, no t_offset); the right file is the same name with 'right'.
# Calibration: Basalt's camera-calibration JSON (cameras 2 and 3 are the
# event cameras, kb4 = equidistant / Kannala-Brandt): the only
# camera-calibration*.json next to the file or in its parent folder is used;
# where both calibrationA and calibrationB lie there, name the one of the
# sequence here, e.g.
#   calibration: {source: file, file: /data/tumvie/camera-calibrationA.json}
# Ground truth (mocap): the sequence's mocap_data.txt (t tx ty tz qx qy qz qw,
# t in microseconds on the events' clock) with groundtruth.file, e.g.
#   groundtruth: {file: /data/tumvie/mocap-desk/mocap_data.txt, stamp_unit: us}
# (stamp_unit us is set below); T_gt_leftcam maps the mocap body to the left
# event camera.
name: tumvie
calibration:
  source: auto
groundtruth:
  stamp_unit: us
sensor:
  width: 1280
  height: 720
