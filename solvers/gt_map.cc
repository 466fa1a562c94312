#include "solvers/gt_map.h"

#include <algorithm>
#include <cmath>

#include "core/time.h"

namespace evtrack {

bool GtMapOptions::Check(std::string* why) const {
  auto fail = [why](const char* key, const std::string& msg) {
    *why = KeyError(std::string("gt_map.") + key, msg);
    return false;
  };
  if (!(event_window_s > 0.0 && event_window_s <= 1.0))
    return fail("event_window_s", "must be in (0, 1] s, got " + std::to_string(event_window_s));
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0))
    return fail("rate_hz", "must be in (0, 1000], got " + std::to_string(rate_hz));
  if (min_points < 1) return fail("min_points", "must be >= 1, got " + std::to_string(min_points));
  if (min_events_per_pixel < 1 || min_events_per_pixel > 255)
    return fail("min_events_per_pixel", "must be in 1..255, got " + std::to_string(min_events_per_pixel));
  if (!(min_depth_m > 0.0)) return fail("min_depth_m", "must be > 0");
  if (!(max_depth_m > min_depth_m)) return fail("max_depth_m", "must be > min_depth_m");
  if (!(max_depth_offset_s >= 0.0)) return fail("max_depth_offset_s", "must be >= 0");
  if (pose_at != "depth_frame" && pose_at != "event")
    return fail("pose_at", "must be depth_frame or event, got '" + pose_at + "'");
  return true;
}

GtMapBuilder::GtMapBuilder(const GtMapOptions& options, const StereoRig& rig, const Trajectory* groundtruth,
                           DepthSource* depth)
    : options_(options), rig_(rig), gt_(groundtruth), depth_(depth) {
  if (!rig_.events_rectified) lut_ = rig_.RectificationLut(CameraSide::kLeft);
}

Status GtMapBuilder::Refresh(int64_t t_ns, const EventStream& recent_left, SemiDenseMap* map,
                             GtMapRefresh* info) {
  *info = GtMapRefresh();
  if (!gt_ || gt_->empty()) return Status::Error("--map gt needs ground-truth poses, the sequence has none");
  if (!depth_ || depth_->size() == 0)
    return Status::Error("--map gt needs ground-truth depth, the sequence has none");
  const PinholeCamera& cam = rig_.rectified;
  const int W = cam.width, H = cam.height;
  const size_t di = depth_->Nearest(t_ns);
  const int64_t t_depth = depth_->t_ns(di);
  if (std::llabs(t_depth - t_ns) > SecToNs(options_.max_depth_offset_s)) {
    info->why_kept = "no depth frame within " + std::to_string(options_.max_depth_offset_s) + " s";
    return Status::Ok();
  }
  SE3 T_world_raw;
  if (!gt_->Interpolate(t_depth, &T_world_raw)) {
    info->why_kept = "depth stamp outside the ground truth";
    return Status::Ok();
  }
  EVTRACK_RETURN_IF_ERROR(depth_->Read(di, &depth_buf_));
  if (depth_buf_.size() != static_cast<size_t>(W) * H)
    return Status::Error("depth frame " + std::to_string(di) + " has " + std::to_string(depth_buf_.size()) +
                         " values, expected " + std::to_string(W) + "x" + std::to_string(H));
  // Pixels with events in the window.
  hit_.assign(static_cast<size_t>(W) * H, 0);
  const bool at_event = options_.pose_at == "event";
  if (at_event) t_last_.assign(hit_.size(), 0);
  const int64_t t0 = t_ns - SecToNs(options_.event_window_s);
  const EventView ev = recent_left.SliceTime(t0, t_ns + 1);
  const int raw_w = rig_.left.width, raw_h = rig_.left.height;
  for (size_t i = 0; i < ev.size; ++i) {
    int x = ev.x[i], y = ev.y[i];
    if (!lut_.empty()) {
      if (x >= raw_w || y >= raw_h) continue;
      const Eigen::Vector2f& r = lut_[static_cast<size_t>(y) * raw_w + x];
      if (!std::isfinite(r.x()) || !std::isfinite(r.y())) continue;
      x = static_cast<int>(std::lround(r.x()));
      y = static_cast<int>(std::lround(r.y()));
    }
    if (x < 0 || y < 0 || x >= W || y >= H) continue;
    uint8_t& h = hit_[static_cast<size_t>(y) * W + x];
    if (h < 255) ++h;
    if (at_event) t_last_[static_cast<size_t>(y) * W + x] = ev.t_ns[i];  // time-sorted: the latest
  }
  const SE3 T_rect_raw_inv = rig_.T_rect_raw_left().inverse();
  const SE3 T_world_rect = T_world_raw * T_rect_raw_inv;
  const SE3 T_rect_world = T_world_rect.inverse();
  // pose_at: event: T_world_rect at an event time, interpolated once per
  // kMemoNs bucket of the window (at the bucket's start: < 0.1 ms of motion).
  constexpr int64_t kMemoNs = 100'000;
  pose_memo_.clear();
  std::vector<uint8_t> memo_ok;
  if (at_event) {
    const size_t buckets = static_cast<size_t>((t_ns - t0) / kMemoNs) + 1;
    pose_memo_.resize(buckets);
    memo_ok.assign(buckets, 0);
  }
  auto pose_at_event = [&](int64_t t) -> const Eigen::Matrix<double, 3, 4>* {
    const size_t b = static_cast<size_t>(std::max<int64_t>(0, t - t0) / kMemoNs);
    if (memo_ok[b] == 0) {
      SE3 T_world_raw_e;
      memo_ok[b] = gt_->Interpolate(t0 + static_cast<int64_t>(b) * kMemoNs, &T_world_raw_e) ? 1 : 2;
      if (memo_ok[b] == 1) {
        const SE3 T = T_world_raw_e * T_rect_raw_inv;
        pose_memo_[b] << T.rotation(), T.translation();
      }
    }
    return memo_ok[b] == 1 ? &pose_memo_[b] : nullptr;
  };
  // The depth in the map's reference frame: the third row of T_rect_world.
  const Eigen::Matrix3d R_rect_world = T_rect_world.rotation();
  const Eigen::Vector3d z_row = R_rect_world.row(2).transpose();
  const double z_off = T_rect_world.translation().z();
  size_t hit_pixels = 0;  // an upper bound of the points: no regrowth
  for (const uint8_t h : hit_) hit_pixels += h >= options_.min_events_per_pixel ? 1 : 0;
  std::vector<MapPoint>& pts = spare_;
  pts.clear();
  pts.reserve(hit_pixels);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const size_t k = static_cast<size_t>(y) * W + x;
      if (hit_[k] < options_.min_events_per_pixel) continue;
      const double z = depth_buf_[k];
      if (!(z >= options_.min_depth_m && z <= options_.max_depth_m)) continue;
      MapPoint mp;
      if (at_event) {
        const Eigen::Matrix<double, 3, 4>* T_world_rect_e = pose_at_event(t_last_[k]);
        if (!T_world_rect_e) continue;
        mp.p_world = T_world_rect_e->leftCols<3>() * cam.BackProject(Eigen::Vector2d(x, y), z) +
                     T_world_rect_e->col(3);
        const double z_ref = z_row.dot(mp.p_world) + z_off;  // in the map's reference frame
        if (!(z_ref > 0)) continue;
        mp.inv_depth = 1.0 / z_ref;
      } else {
        mp.p_world = T_world_rect * cam.BackProject(Eigen::Vector2d(x, y), z);
        mp.inv_depth = 1.0 / z;
      }
      mp.inv_depth_var = 0.0;
      pts.push_back(mp);
    }
  }
  info->candidates = static_cast<int>(pts.size());
  if (info->candidates < options_.min_points) {
    info->why_kept =
        std::to_string(info->candidates) + " points < min_points " + std::to_string(options_.min_points);
    return Status::Ok();
  }
  std::swap(map->points, pts);  // the old points' memory is the next refresh's
  map->T_world_ref = T_world_rect;
  map->t_ns = t_depth;
  info->replaced = true;
  return Status::Ok();
}

}  // namespace evtrack
