#pragma once
// A ROS bag (ESVO's rpg_* / upenn bags, or any bag with event topics) behind
// the Sequence interface.
//
// Events: the dataset config's topics (default /davis/left/events,
// /davis/right/events), dvs_msgs/EventArray, prophesee_event_msgs/EventArray
// (VECtor; the same layout) or event_camera_msgs/EventPacket (evt3); when the configured topic is absent, the event topic whose name
// contains "left" (resp. "right"), or the only event topic (then monocular).
// Each EventSource streams the bag chunk by chunk; events outside the sensor
// (width x height) are an error naming the message. Messages of one topic
// that overlap in time are merged in time order within a ReadUntil call (an
// event older than an earlier call's t_end is delivered late, not dropped).
// Calibration: the config's (inline or file), else the CameraInfo topics
// (first message of each; R and P used as the rectification), else none:
// the rig then has only the sensor size (fx = 0, rig().Check() fails) and
// name() says "uncalibrated" - pass --dataset for such bags (rpg).
// Ground truth: the config's TUM file, else PoseStamped / Odometry messages of
// the ground-truth topic (header stamps), adjusted by the config.
// t_begin/t_end: the bag's record times (from the index).
#include <memory>
#include <string>

#include "core/io/dataset_config.h"
#include "core/io/rosbag.h"
#include "core/io/sequence.h"

namespace evtrack {

Status OpenBagSequence(const std::string& path, const DatasetConfig& config, std::unique_ptr<Sequence>* out);

// EventSource over one topic of a bag (dvs_msgs/EventArray or
// event_camera_msgs/EventPacket evt3). width/height: sensor size for the
// bounds check (0 = take it from the messages).
Status OpenBagEventSource(const BagReader& bag, const std::string& topic, int width, int height,
                          std::unique_ptr<EventSource>* out);

// Registers the "rosbag" format (probe: a file starting with the bag magic).
void RegisterRosbagFormat();

}  // namespace evtrack
