#pragma once
// Ground-truth local map (`--map gt`): the tracker is judged against a
// perfect semi-dense map built from ground-truth depth.
//
// At a refresh time t: the rectified left pixels that received at least
// min_events_per_pixel left events in [t - event_window_s, t] (1: every pixel
// with an event, noise included; 2 drops most isolated noise events, a
// stand-in for a mapper that keeps only matched edges), with valid depth (0 < z within
// [min_depth_m, max_depth_m]) in the depth frame nearest to t (at most
// max_depth_offset_s away), are back-projected with the rectified camera at
// that depth and placed in the WORLD frame with the ground-truth pose at the
// depth frame's stamp (T_world_rect = T_world_rawleft * T_rect_raw^-1). Pixels
// are visited in row-major order, so the map is deterministic.
// pose_at: event places each pixel with the ground-truth pose at its latest
// event in the window instead (the depth still the depth frame's at that
// pixel): the pixel shows the edge where it was at that event, so the point
// lands on the edge. With depth_frame the points of pixels that fired after
// the depth frame lie ahead of their edge by the camera's motion over
// (event - depth frame) (0..event_window_s + the frame's offset), which a
// tracker aligning the map absorbs as a lag (docs/lag.md). A refresh that
// gives fewer than `min_points` points keeps the previous map (as the
// reference does when its mapper has too few points).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/config.h"
#include "core/events.h"
#include "core/io/sequence.h"
#include "core/map.h"
#include "core/trajectory.h"

namespace evtrack {

struct GtMapOptions {
  double event_window_s = 0.02;
  double rate_hz = 20.0;  // mapping rate
  int min_points = 500;
  double min_depth_m = 0.05;
  double max_depth_m = 1000.0;
  double max_depth_offset_s = 0.03;     // depth frame must lie this close to t
  int min_events_per_pixel = 1;         // events in the window for a pixel to become a point (1..255)
  std::string pose_at = "depth_frame";  // depth_frame | event (see above)

  template <class Self, class V>
  static void Fields(Self& s, V&& v) {
    v("event_window_s", s.event_window_s);
    v("rate_hz", s.rate_hz);
    v("min_points", s.min_points);
    v("min_depth_m", s.min_depth_m);
    v("max_depth_m", s.max_depth_m);
    v("max_depth_offset_s", s.max_depth_offset_s);
    v("min_events_per_pixel", s.min_events_per_pixel);
    v("pose_at", s.pose_at);
  }
  void Read(YamlReader& r) { ReadFields(r, this); }
  bool Check(std::string* why) const;  // keys named "gt_map.*"
  YAML::Node ToYaml() const { return FieldsToYaml(*this); }
};

struct GtMapRefresh {
  bool replaced = false;  // false: previous map kept
  int candidates = 0;     // points the refresh produced
  std::string why_kept;   // reason the previous map was kept
};

class GtMapBuilder {
 public:
  // `groundtruth` (T_world_rawleft) and `depth` must outlive the builder.
  GtMapBuilder(const GtMapOptions& options, const StereoRig& rig, const Trajectory* groundtruth,
               DepthSource* depth);
  // recent_left: raw left events covering at least [t - window, t] (older
  // or newer events are ignored). Replaces *map unless too few points.
  Status Refresh(int64_t t_ns, const EventStream& recent_left, SemiDenseMap* map, GtMapRefresh* info);

  const GtMapOptions& options() const { return options_; }

 private:
  GtMapOptions options_;
  const StereoRig& rig_;
  const Trajectory* gt_;
  DepthSource* depth_;
  std::vector<Eigen::Vector2f> lut_;  // raw left pixel -> rectified (empty if events are rectified)
  std::vector<float> depth_buf_;
  std::vector<uint8_t> hit_;
  std::vector<int64_t> t_last_;  // pose_at: event: the latest event per pixel
  // pose_at: event: T_world_rect per 0.1 ms of the window, as [R | t] (a
  // matrix product per point instead of a quaternion rotation).
  std::vector<Eigen::Matrix<double, 3, 4>> pose_memo_;
  // The points of the map before the last replacement, whose memory the next
  // refresh refills (no allocation or page faults once warm).
  std::vector<MapPoint> spare_;
};

}  // namespace evtrack
