# VECtor (Gao et al. 2022; Prophesee Gen3 stereo, 640 x 480): ROS bags with
# prophesee_event_msgs/EventArray (read like dvs_msgs/EventArray, whose layout
# and md5 sum it shares). The event topics below are VECtor's; if a bag names
# them otherwise, the event topics whose names contain "left" / "right" are
# used. Calibration: give the sequence's calibration with calibration.file
# (format kalibr: a camchain whose cam0 / cam1 are the two event cameras, or
# the project's calib.yaml); ground truth: a TUM file with groundtruth.file.
name: vector
topics:
  left_events: /prophesee/left/events
  right_events: /prophesee/right/events
sensor:
  width: 640
  height: 480
