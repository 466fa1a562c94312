// The stereo mapper on the built-in simulated planar sequence, fed with
// ground-truth poses (the tracking loop is not involved): its fused inverse
// depth must agree with the simulator's ground-truth depth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "core/io/sequence.h"
#include "core/time.h"
#include "representations/time_surface.h"
#include "solvers/mapping/stereo_mapper.h"

namespace evtrack {
namespace {

struct Eval {
  int points = 0;
  double median_rel_err = 1.0;
  double frac_within_5pct = 0.0;
};

Eval Evaluate(const SemiDenseMap& map, const PinholeCamera& cam, DepthSource* depth) {
  Eval ev;
  const size_t di = depth->Nearest(map.t_ns);
  std::vector<float> d;
  EXPECT_TRUE(depth->Read(di, &d).ok());
  const SE3 T_ref_world = map.T_world_ref.inverse();
  std::vector<double> errs;
  for (const MapPoint& mp : map.points) {
    const Eigen::Vector3d p = T_ref_world * mp.p_world;
    const Eigen::Vector2d px = cam.Project(p);
    const int x = static_cast<int>(std::lround(px.x())), y = static_cast<int>(std::lround(px.y()));
    if (x < 0 || y < 0 || x >= cam.width || y >= cam.height) continue;
    const double z = d[static_cast<size_t>(y) * cam.width + x];
    if (!(z > 0)) continue;
    errs.push_back(std::abs(1.0 / mp.inv_depth - z) / z);
  }
  ev.points = static_cast<int>(map.size());
  if (errs.empty()) return ev;
  std::sort(errs.begin(), errs.end());
  ev.median_rel_err = errs[errs.size() / 2];
  ev.frac_within_5pct =
      static_cast<double>(std::upper_bound(errs.begin(), errs.end(), 0.05) - errs.begin()) / errs.size();
  return ev;
}

TEST(StereoMapperSim, PlanarInverseDepthAgreesWithGroundTruthDepth) {
  SequenceOpenOptions so;
  so.duration_s = 1.6;
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenSequence("simu_office_planar", so, &seq).ok());
  const StereoRig& rig = seq->rig();
  ASSERT_TRUE(seq->groundtruth() != nullptr && seq->has_depth());
  std::unique_ptr<DepthSource> depth;
  ASSERT_TRUE(seq->OpenDepth(&depth).ok());
  // Ground truth as poses of the rectified left camera.
  Trajectory gt;
  for (const StampedPose& sp : seq->groundtruth()->poses())
    gt.Append(sp.t_ns, sp.T_world_cam * rig.T_rect_raw_left().inverse());

  std::unique_ptr<EventSource> src_l, src_r;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src_l).ok());
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kRight, &src_r).ok());
  TimeSurface ts_l(rig, CameraSide::kLeft), ts_r(rig, CameraSide::kRight);
  StereoMapperOptions options;
  StereoMapper mapper(options, rig);
  EventStream recent, chunk;
  SemiDenseMap map;
  const bool verbose = std::getenv("EVTRACK_TEST_VERBOSE") != nullptr;
  const int64_t t0 = seq->t_begin_ns(), dt = SecToNs(1.0 / options.rate_hz);
  int published_after_1s = 0;
  Eval last;
  for (int64_t t = t0 + dt; t <= seq->t_end_ns(); t += dt) {
    chunk.Clear();
    ASSERT_TRUE(src_l->ReadUntil(t + 1, &chunk).ok());
    ts_l.AddEvents(chunk.All());
    recent.Append(chunk.All());
    recent.EraseBefore(t - SecToNs(0.05));
    chunk.Clear();
    ASSERT_TRUE(src_r->ReadUntil(t + 1, &chunk).ok());
    ts_r.AddEvents(chunk.All());
    const int W = ts_l.width(), H = ts_l.height();
    TrackingImage L(W, H, ts_l.BuildPositive(t), {}, t), R(W, H, ts_r.BuildPositive(t), {}, t);
    MapperInput in;
    in.t_ns = t;
    in.ts_left = &L;
    in.ts_right = &R;
    in.recent_left = recent.All();
    ASSERT_TRUE(gt.Interpolate(t, &in.T_world_ref));
    in.poses = &gt;
    MapperTick tick;
    ASSERT_TRUE(mapper.Tick(in, &map, &tick).ok());
    if (verbose)
      std::printf(
          "t=%.2f init=%d pub=%d ev=%d matched=%d refined=%d kept=%d fused=%d map=%d it=%.1f %.1f/%.1f/%.1f "
          "ms %s\n",
          NsToSec(t - t0), tick.initialising, tick.published, tick.events, tick.matched, tick.refined,
          tick.kept, tick.fusions, tick.map_points, tick.iterations_mean, tick.match_ms, tick.refine_ms,
          tick.fuse_ms, tick.message.c_str());
    if (t - t0 >= SecToNs(1.0) && tick.published) {
      ++published_after_1s;
      last = Evaluate(map, rig.rectified, depth.get());
      if (verbose)
        std::printf("  points %d median rel err %.4f within 5%%: %.3f\n", last.points, last.median_rel_err,
                    last.frac_within_5pct);
      EXPECT_GE(last.points, 1500);
      EXPECT_LE(last.median_rel_err, 0.03);
    }
  }
  EXPECT_GE(published_after_1s, 8);
  EXPECT_TRUE(mapper.initialized());
}

}  // namespace
}  // namespace evtrack
