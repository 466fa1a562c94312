#pragma once
// Dataset configs (`--dataset configs/datasets/X.yaml`): how to read a
// dataset's files - topics, calibration, ground truth, time offset. Every key
// is optional (a missing key keeps the default below); unknown keys are errors
// naming the file and the key (config.h rules).
//
//   name: rpg
//   topics:                           # ROS bags
//     left_events: /davis/left/events        (dvs_msgs/EventArray or
//     right_events: /davis/right/events       event_camera_msgs/EventPacket)
//     left_camera_info: /davis/left/camera_info
//     right_camera_info: /davis/right/camera_info
//     groundtruth: /optitrack/davis_stereo   (PoseStamped or Odometry; empty:
//                                              the first such topic in the bag)
//   calibration:
//     source: auto      # auto | inline | file | camera_info | none
//                       # auto: inline if given, else file if given, else the
//                       # format's own (camera_info topics, DSEC/ECD files)
//     file: ""          # relative to this config file's folder, or absolute
//     format: ""        # esvo | kalibr | dsec | evtrack ("" = detect)
//     left:  { ESVO camera YAML keys, see calib_readers.h }
//     right: { ... }    # T_right_left inside left (or right)
//   groundtruth:
//     file: ""          # a TUM file replacing the format's own ground truth
//     time_offset_s: 0  # added to ground-truth stamps (onto the event clock);
//                       # exact to the ns, |offset| <= 4e9 s (Unix time fits)
//     stamp_unit: s     # unit of the file's first column: s | ms | us | ns
//                       # (TUM-VIE's mocap_data.txt: us)
//     T_gt_leftcam: []  # 16 numbers row-major: T_world_leftcam = T_world_gt * T_gt_leftcam
//   sensor:
//     width: 0          # resolution for formats that do not store it (ECD:
//     height: 0         # 0 = DAVIS240C 240 x 180)
//   dsec:
//     right_events: ""  # right events.h5 ("" = the left path with 'left' -> 'right')
#include <string>

#include "core/camera.h"
#include "core/config.h"
#include "core/geometry.h"
#include "core/status.h"

namespace evtrack {

struct DatasetConfig {
  std::string name;
  std::string file;  // the YAML it came from ("" = defaults)

  std::string left_events_topic = "/davis/left/events";
  std::string right_events_topic = "/davis/right/events";
  std::string left_camera_info_topic = "/davis/left/camera_info";
  std::string right_camera_info_topic = "/davis/right/camera_info";
  std::string groundtruth_topic;

  std::string calibration_source = "auto";
  std::string calibration_file;  // resolved to an absolute or cwd-relative path
  std::string calibration_format;
  bool has_inline_calibration = false;
  StereoRig inline_rig;

  std::string groundtruth_file;  // resolved
  // groundtruth.time_offset_s, parsed exactly (9 decimals kept, so that a
  // Unix-time offset onto a sensor clock starting at 0 keeps nanoseconds).
  int64_t groundtruth_time_offset_ns = 0;
  int64_t groundtruth_ns_per_stamp_unit = 1000000000LL;  // groundtruth.stamp_unit
  SE3 T_gt_leftcam;

  int sensor_width = 0;
  int sensor_height = 0;

  std::string dsec_right_events;  // resolved

  // Throws evtrack::Error naming the file and the key.
  void Read(YamlReader& r);
  bool Check(std::string* why) const;
};

// Loads and checks a dataset config; an empty path gives the defaults.
Status LoadDatasetConfig(const std::string& path, DatasetConfig* out);

// The calibration the config itself provides (source auto/inline/file):
// *found = false if it provides none (the format then uses its own).
Status ConfigCalibration(const DatasetConfig& config, StereoRig* rig, bool* found);

// Ground truth adjusted by the config: stamps + offset, T * T_gt_leftcam.
class Trajectory;
// Reads `path` (a TUM file; groundtruth.file) with the config's stamp unit.
Status ReadConfigGroundtruth(const DatasetConfig& config, const std::string& path, Trajectory* traj);
void ApplyGroundtruthConfig(const DatasetConfig& config, Trajectory* traj);

}  // namespace evtrack
