#pragma once
// Writes any Sequence (or a time slice of it) as a ROS bag for tools that
// read dvs_msgs (ESVO, rpg_dvs_ros):
//   /davis/left/events, /davis/right/events   dvs_msgs/EventArray, one message
//                                            per message_ns of events (stamp =
//                                            the window's start)
//   /davis/left/camera_info, /davis/right/camera_info
//                                            sensor_msgs/CameraInfo, once at the
//                                            start, if the rig is calibrated
//                                            (K, D of the raw camera; R, P of the
//                                            rectification, P_right[0][3] = -f b)
//   /groundtruth/pose                        geometry_msgs/PoseStamped,
//                                            T_world_leftcam (if ground truth)
// The connections carry the real md5 sums and message definitions, so
// `rosbag play` advertises them as the ROS packages do. Streams in slices.
// Bag record times must be >= 0: sources on a clock before the epoch are
// refused. The bag reader of this project reads the result back (tests).
#include <cstdint>
#include <string>

#include "core/io/sequence.h"

namespace evtrack {

struct DvsBagExportOptions {
  int64_t message_ns = 1000000;      // 1 ms of events per EventArray
  std::string compression = "none";  // none | lz4 | bz2
};

// t0_ns <= t < t1_ns as in WriteSequenceFolder (clamped to the sequence).
Status WriteDvsBag(const Sequence& src, const std::string& path, int64_t t0_ns, int64_t t1_ns,
                   const DvsBagExportOptions& options = DvsBagExportOptions());

}  // namespace evtrack
