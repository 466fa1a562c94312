#include "core/sim/simulator.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/progress.h"
#include "core/time.h"

namespace evtrack {
namespace sim {

bool SimulatorOptions::Check(std::string* why) const {
  auto fail = [&](const std::string& m) {
    *why = m;
    return false;
  };
  if (width < 8 || height < 8 || width > 4096 || height > 4096)
    return fail("width/height must be in [8, 4096]");
  if (!(focal_px > 0)) return fail("focal_px must be > 0");
  if (stereo && !(baseline_m > 0)) return fail("baseline_m must be > 0");
  if (!events.Check(why)) return false;
  if (!(max_px_per_step > 0) || max_px_per_step > 5) return fail("max_px_per_step must be in (0, 5]");
  if (min_step_us < 1 || max_step_us < min_step_us) return fail("need 1 <= min_step_us <= max_step_us");
  if (!(depth_rate_hz >= 0) || depth_rate_hz > 1000)
    return fail("depth_rate_hz must be in [0, 1000] (0: no depth)");
  if (!(gt_rate_hz > 0) || gt_rate_hz > 10000) return fail("gt_rate_hz must be in (0, 10000]");
  if (!(duration_s > 0) || duration_s > 3600) return fail("duration_s must be in (0, 3600]");
  if (t_begin_ns % 1000 != 0) return fail("t_begin_ns must be a whole microsecond");
  return true;
}

StereoRig SimulatorOptions::Rig() const {
  StereoRig rig = StereoRig::Rectified(width, height, focal_px, cx, cy, baseline_m);
  rig.has_right = stereo;
  return rig;
}

YAML::Node SimulatorOptions::ToYaml() const {
  YAML::Node n;
  n["width"] = width;
  n["height"] = height;
  n["focal_px"] = focal_px;
  n["cx"] = cx;
  n["cy"] = cy;
  n["baseline_m"] = baseline_m;
  n["stereo"] = stereo;
  n["C_pos"] = events.C_pos;
  n["C_neg"] = events.C_neg;
  n["sigma_C"] = events.sigma_C;
  n["refractory_us"] = events.refractory_us;
  n["noise_rate_hz"] = events.noise_rate_hz;
  n["log_eps"] = events.log_eps;
  n["max_px_per_step"] = max_px_per_step;
  n["min_step_us"] = min_step_us;
  n["max_step_us"] = max_step_us;
  n["depth_rate_hz"] = depth_rate_hz;
  n["gt_rate_hz"] = gt_rate_hz;
  n["duration_s"] = duration_s;
  n["t_begin"] = FormatSec9(t_begin_ns);
  n["seed"] = seed;
  return n;
}

Simulator::Simulator(const Scene& scene, const Motion& motion, const SimulatorOptions& o)
    : scene_(scene), motion_(motion), o_(o), rig_(o.Rig()) {
  t_begin_ = o.t_begin_ns;
  t_end_ = t_begin_ + static_cast<int64_t>(std::llround(o.duration_s * 1e6)) * 1000;
}

SE3 Simulator::T_world_left(int64_t t_ns) const { return motion_.T_world_cam(NsToSec(t_ns - t_begin_)); }

Trajectory Simulator::GroundTruth() const {
  Trajectory gt;
  const double period_ns = 1e9 / o_.gt_rate_hz;
  for (int64_t k = 0;; ++k) {
    const int64_t t = t_begin_ + static_cast<int64_t>(std::llround(k * period_ns));
    if (t > t_end_) break;
    gt.Append(t, T_world_left(t));
  }
  return gt;
}

double Simulator::MaxFlowPxPerS(int64_t t_ns) const {
  const PinholeCamera& cam = rig_.rectified;
  const SE3 T0 = T_world_left(t_ns);
  const int64_t h_ns = kNsPerMs;
  const SE3 T1_inv = T_world_left(t_ns + h_ns).inverse();
  const Eigen::Matrix3d R0 = T0.rotation();
  double max_px = 0;
  const int nx = 9, ny = 7;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = (cam.width - 1) * i / double(nx - 1), y = (cam.height - 1) * j / double(ny - 1);
      const Eigen::Vector3d d((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1.0);
      double s = 0;
      int q = -1;
      if (!scene_.Intersect(T0.translation(), R0 * d, &s, &q)) continue;
      const Eigen::Vector3d p1 = T1_inv * (T0.translation() + s * (R0 * d));
      if (p1.z() <= 1e-3) continue;
      const double x1 = cam.fx * p1.x() / p1.z() + cam.cx, y1 = cam.fy * p1.y() / p1.z() + cam.cy;
      max_px = std::max(max_px, std::hypot(x1 - x, y1 - y));
    }
  return max_px / NsToSec(h_ns);
}

Status Simulator::Run(const EventChunkFn& on_events, const DepthFrameFn& on_depth, const std::string& label,
                      SimulationSummary* summary) {
  std::string why;
  if (!o_.Check(&why)) return Status::Error("simulator options: " + why);
  const auto wall0 = std::chrono::steady_clock::now();
  *summary = SimulationSummary();
  const PinholeCamera& cam = rig_.rectified;
  const int n = cam.width * cam.height;
  const int sides = o_.stereo ? 2 : 1;
  Renderer renderer(scene_, cam);
  const SE3 T_left_right(Eigen::Matrix3d::Identity(), Eigen::Vector3d(o_.baseline_m, 0, 0));
  std::vector<std::vector<float>> img(sides, std::vector<float>(n));
  std::vector<EventGenerator> gens;
  for (int s = 0; s < sides; ++s) {
    EventGeneratorOptions eo = o_.events;
    eo.seed = MixSeed(o_.seed, 30 + s);
    gens.emplace_back(cam.width, cam.height, eo);
  }
  std::vector<EventStream> chunk(sides);
  auto render = [&](int64_t t) {
    const SE3 T_wl = T_world_left(t);
    renderer.Render(T_wl, img[0].data(), nullptr);
    if (sides > 1) renderer.Render(T_wl * T_left_right, img[1].data(), nullptr);
  };
  auto flush = [&](size_t min_size) -> Status {
    for (int s = 0; s < sides; ++s) {
      if (chunk[s].size() < min_size || chunk[s].empty()) continue;
      EVTRACK_RETURN_IF_ERROR(on_events(static_cast<CameraSide>(s), chunk[s]));
      EventCounts& c = s == 0 ? summary->left : summary->right;
      const size_t pos = chunk[s].CountPositive();
      c.total += chunk[s].size();
      c.positive += pos;
      c.negative += chunk[s].size() - pos;
      chunk[s].Clear();
    }
    return Status::Ok();
  };
  // Depth frames at exact stamps.
  std::vector<float> depth(n);
  const double depth_period_ns = o_.depth_rate_hz > 0 ? 1e9 / o_.depth_rate_hz : 0;
  int64_t depth_k = 0;
  auto depth_until = [&](int64_t t) -> Status {
    if (!on_depth || depth_period_ns <= 0) return Status::Ok();
    while (true) {
      const int64_t td = t_begin_ + static_cast<int64_t>(std::llround(depth_k * depth_period_ns));
      if (td > t || td > t_end_) break;
      renderer.Render(T_world_left(td), nullptr, depth.data());
      // Round to 16 mantissa bits (relative error <= 2^-17, 15 um at 2 m): the
      // frames then compress ~3x better.
      for (float& d : depth) {
        uint32_t b;
        std::memcpy(&b, &d, 4);
        b = (b + 0x40u) & ~0x7Fu;
        std::memcpy(&d, &b, 4);
      }
      EVTRACK_RETURN_IF_ERROR(on_depth(td, depth.data()));
      ++summary->depth_frames;
      ++depth_k;
    }
    return Status::Ok();
  };

  render(t_begin_);
  for (int s = 0; s < sides; ++s) gens[s].Init(img[s].data(), t_begin_);
  EVTRACK_RETURN_IF_ERROR(depth_until(t_begin_));
  ProgressBar bar(label, (t_end_ - t_begin_) / kNsPerMs, o_.progress);
  int64_t t = t_begin_;
  while (t < t_end_) {
    const double flow = MaxFlowPxPerS(t);
    int64_t step_us = flow > 0 ? static_cast<int64_t>(o_.max_px_per_step / flow * 1e6) : o_.max_step_us;
    step_us = std::clamp(step_us, o_.min_step_us, o_.max_step_us);
    const int64_t t_next = std::min(t + step_us * 1000, t_end_);
    render(t_next);
    for (int s = 0; s < sides; ++s) gens[s].Step(img[s].data(), t_next, &chunk[s]);
    ++summary->steps;
    EVTRACK_RETURN_IF_ERROR(flush(1 << 18));
    EVTRACK_RETURN_IF_ERROR(depth_until(t_next));
    t = t_next;
    bar.Update((t - t_begin_) / kNsPerMs);
  }
  EVTRACK_RETURN_IF_ERROR(flush(0));
  bar.Finish();
  summary->noise_left = gens[0].noise_events();
  if (sides > 1) summary->noise_right = gens[1].noise_events();
  summary->duration_s = NsToSec(t_end_ - t_begin_);
  const Trajectory gt = GroundTruth();
  summary->mean_speed_mps = gt.PathLengthM() / std::max(1e-9, gt.DurationSec());
  for (const StampedPose& p : gt.poses())
    summary->max_rotation_deg = std::max(
        summary->max_rotation_deg,
        RotationAngle(gt[0].T_world_cam.rotation().transpose() * p.T_world_cam.rotation()) * 180 / M_PI);
  summary->wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return Status::Ok();
}

Scene MakeSpecScene(const SimulationSpec& spec, uint64_t seed) {
  return MakeScene(spec.scene, MixSeed(seed, 1));
}

std::unique_ptr<Motion> MakeSpecMotion(const SimulationSpec& spec, uint64_t seed, const Scene& scene) {
  return MakeMotion(spec.motion, MixSeed(seed, 2), scene.wall_z, spec.hover);
}

}  // namespace sim
}  // namespace evtrack
