#include "solvers/pipeline.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/progress.h"
#include "core/time.h"
#include "representations/representation.h"
#include "solvers/degeneracy.h"
#include "solvers/gt_map.h"
#include "solvers/tracker.h"

namespace evtrack {

namespace {
using Clock = std::chrono::steady_clock;
double MsSince(double t0_ms) { return ThreadCpuMs() - t0_ms; }
}  // namespace

Status RunOfflinePipeline(const Sequence& seq, const TrackerConfig& config, const RunOptions& options,
                          RunResult* result) {
  *result = RunResult();
  if (options.map_source != "gt")
    return Status::Error("unknown map source '" + options.map_source +
                         "': only 'gt' (ground-truth depth) exists until a stereo mapper is available");
  const Trajectory* gt = seq.groundtruth();
  if (!gt || gt->empty())
    return Status::Error(seq.path() + ": --map gt needs ground-truth poses and this sequence has none");
  if (!seq.has_depth())
    return Status::Error(seq.path() +
                         ": --map gt needs ground-truth depth and this sequence has none "
                         "(no stereo mapper yet)");
  std::unique_ptr<DepthSource> depth;
  EVTRACK_RETURN_IF_ERROR(seq.OpenDepth(&depth));
  std::unique_ptr<EventSource> src;
  EVTRACK_RETURN_IF_ERROR(seq.OpenEvents(CameraSide::kLeft, &src));

  const StereoRig& rig = seq.rig();
  const PinholeCamera& cam = rig.rectified;
  std::unique_ptr<RepresentationPolicy> policy = config.CreatePolicy();
  const bool need_em = policy->MayUse(RepresentationKind::kEm) || !options.snapshot_at_s.empty();
  std::unique_ptr<Representation> ts, em;
  {
    YamlReader r = config.RepresentationReader("ts");
    ts = CreateRepresentation("ts", &r, rig, CameraSide::kLeft);
  }
  if (need_em) {
    YamlReader r = config.RepresentationReader("em");
    em = CreateRepresentation("em", &r, rig, CameraSide::kLeft);
  }
  const Tracker tracker(config.tracker);
  const DegeneracyAnalyzer analyzer(config.degeneracy);
  GtMapBuilder mapper(config.gt_map, rig, gt, depth.get());
  if (!options.snapshot_at_s.empty() && !options.on_snapshot)
    return Status::Error("snapshots requested without a snapshot writer");

  const int64_t t_begin = seq.t_begin_ns();
  const int64_t t0 = t_begin + (options.start_s > 0 ? SecToNs(options.start_s) : 0);
  int64_t t_stop = seq.t_end_ns();
  if (options.end_s > 0) t_stop = std::min(t_stop, t_begin + SecToNs(options.end_s));
  if (t_stop <= t0)
    return Status::Error("empty time range: start " + FormatSec9(t0 - t_begin) + " s >= end " +
                         FormatSec9(t_stop - t_begin) + " s");
  const int64_t dt_track = SecToNs(1.0 / config.pipeline.tracking_rate_hz);
  const int64_t dt_map = SecToNs(1.0 / config.gt_map.rate_hz);
  const int64_t window = SecToNs(config.gt_map.event_window_s);
  const int64_t n_ticks = (t_stop - t0) / dt_track;

  std::vector<double> snaps = options.snapshot_at_s;
  std::sort(snaps.begin(), snaps.end());
  size_t next_snap = 0;

  const auto wall0 = Clock::now();
  ProgressBar bar("tracking " + seq.name(), std::max<int64_t>(1, n_ticks), options.progress);
  EventStream chunk, recent;
  SemiDenseMap map;
  bool have_map = false, have_pose = false, waiting = false;
  int64_t last_map_t = 0;
  SE3 T_world_cam, T_world_prev;  // rectified left camera
  bool have_prev = false;
  uint64_t events_total = 0, events_at_last_frame = 0;
  bool has_prev_decision = false;
  RepresentationKind prev_decision = RepresentationKind::kTs;
  const SE3 T_raw_rect = rig.T_rect_raw_left().inverse();
  std::vector<Eigen::Vector3d> points_ref;

  double sum_solve = 0, sum_iter = 0, sum_ts = 0, sum_em = 0, sum_deg = 0, sum_frame = 0;
  int n_solved = 0, n_ts = 0, n_em = 0;

  auto feed = [&](int64_t t_until_ns) -> Status {
    chunk.Clear();
    EVTRACK_RETURN_IF_ERROR(src->ReadUntil(t_until_ns, &chunk));
    if (chunk.empty()) return Status::Ok();
    const EventView v = chunk.All();
    ts->AddEvents(v);
    if (em) em->AddEvents(v);
    recent.Append(v);
    events_total += chunk.size();
    return Status::Ok();
  };
  // Events before the start warm the representations up.
  {
    const int64_t chunk_ns = std::max<int64_t>(1, SecToNs(options.event_chunk_s));
    for (int64_t t = t_begin; t < t0; t = std::min(t0, t + chunk_ns)) {
      EVTRACK_RETURN_IF_ERROR(feed(std::min(t0, t + chunk_ns) + 1));
      recent.EraseBefore(t - window);
    }
  }

  for (int64_t k = 1; k <= n_ticks; ++k) {
    const int64_t t = t0 + k * dt_track;
    EVTRACK_RETURN_IF_ERROR(feed(t + 1));
    recent.EraseBefore(t - window);
    bar.Update(k);

    // Map refresh.
    bool refreshed = false;
    if ((!have_map && t - t0 >= window) || (have_map && t - last_map_t >= dt_map)) {
      GtMapRefresh info;
      EVTRACK_RETURN_IF_ERROR(mapper.Refresh(t, recent, &map, &info));
      if (info.replaced) {
        have_map = true;
        refreshed = true;
        last_map_t = t;
        ++result->map_refreshes;
      } else {
        if (have_map) last_map_t = t;  // try again at the next mapping tick
        ++result->map_refreshes_kept;
        VLOG(1) << "map refresh at " << FormatSec9(t - t_begin)
                << " s kept the previous map: " << info.why_kept;
      }
    }
    if (!have_map) continue;

    SE3 T_gt_rect;
    SE3 T_gt_raw;
    const bool have_gt = gt->Interpolate(t, &T_gt_raw);
    if (have_gt) T_gt_rect = T_gt_raw * T_raw_rect;
    if (waiting && refreshed && have_gt) {
      waiting = false;
      have_pose = true;
      T_world_cam = T_gt_rect;
      have_prev = false;
    }
    if (!have_pose) {
      if (!have_gt) continue;  // ground truth not started yet
      T_world_cam = T_gt_rect;
      have_pose = true;
    }

    FrameRecord rec;
    rec.t_ns = t;
    rec.points_map = static_cast<int>(map.size());
    rec.lambda_mode = LambdaModeName(policy->lambda_mode());
    if (waiting) {
      rec.lost = true;
      rec.lost_reason = "waiting for a map refresh";
      rec.termination = "not_solved";
      result->frames.push_back(rec);
      ++result->lost_frames;
      events_at_last_frame = events_total;
      continue;
    }

    // Initial guess.
    SE3 T_init = T_world_cam;
    if (config.tracker.motion_model == "constant_velocity" && have_prev)
      T_init = T_world_cam * (T_world_prev.inverse() * T_world_cam);

    double c0 = ThreadCpuMs();
    std::shared_ptr<const TrackingImage> ts_img = ts->Build(t);
    rec.ts_build_ms = MsSince(c0);
    c0 = ThreadCpuMs();
    SE3 T_cur_ref_init;
    tracker.SelectPoints(map, T_init, cam, *ts_img, MixSeed(options.seed, static_cast<uint64_t>(k)),
                         &points_ref, &T_cur_ref_init);
    const double select_ms = MsSince(c0);
    c0 = ThreadCpuMs();
    const DegeneracyResult deg = analyzer.Analyze(*ts_img, cam, points_ref, T_cur_ref_init);
    rec.degeneracy_ms = MsSince(c0);
    rec.lambda_canonical = deg.lambda_canonical;
    rec.lambda_esvo = deg.lambda_esvo;
    rec.lambda = deg.Lambda(policy->lambda_mode());

    FrameContext ctx;
    ctx.t_ns = t;
    ctx.frame_index = static_cast<int>(k);
    ctx.lambda_canonical = deg.lambda_canonical;
    ctx.lambda_esvo = deg.lambda_esvo;
    ctx.events_total = events_total;
    ctx.events_since_last_frame = events_total - events_at_last_frame;
    ctx.has_previous = has_prev_decision;
    ctx.previous = prev_decision;
    const RepresentationKind kind = policy->Decide(ctx);
    has_prev_decision = true;
    prev_decision = kind;
    events_at_last_frame = events_total;

    std::shared_ptr<const TrackingImage> em_img;
    if (kind == RepresentationKind::kEm) {
      CHECK(em) << "policy '" << policy->name() << "' chose EM but declared it never would";
      c0 = ThreadCpuMs();
      em_img = em->Build(t);
      rec.em_build_ms = MsSince(c0);
    }
    const TrackingImage& img = kind == RepresentationKind::kEm ? *em_img : *ts_img;
    TrackResult tr = tracker.Solve(img, cam, points_ref, T_cur_ref_init);
    // Keep the pipeline's bookkeeping, take the solver's fields.
    rec.representation = RepresentationKindName(kind);
    rec.iterations = tr.record.iterations;
    rec.cost_initial = tr.record.cost_initial;
    rec.cost_final = tr.record.cost_final;
    rec.points_sampled = tr.record.points_sampled;
    rec.points_valid = tr.record.points_valid;
    rec.points_inlier = tr.record.points_inlier;
    rec.solve_ms = tr.record.solve_ms + select_ms;
    rec.termination = tr.record.termination;
    rec.lost = !tr.ok;
    rec.lost_reason = tr.lost_reason;

    ++n_solved;
    sum_solve += rec.solve_ms;
    sum_iter += rec.iterations;
    sum_ts += rec.ts_build_ms;
    ++n_ts;
    sum_deg += rec.degeneracy_ms;
    if (kind == RepresentationKind::kEm) {
      sum_em += rec.em_build_ms;
      ++n_em;
    }
    sum_frame += rec.ts_build_ms + rec.em_build_ms + rec.degeneracy_ms + rec.solve_ms;

    const SE3 T_solved = map.T_world_ref * tr.T_cur_ref.inverse();
    if (tr.ok) {
      T_world_prev = T_world_cam;
      have_prev = true;
      T_world_cam = T_solved;
      result->trajectory.Append(img.t_ns(), T_world_cam * rig.T_rect_raw_left());
    } else {
      ++result->lost_frames;
      waiting = true;
      VLOG(1) << "frame at " << FormatSec9(t - t_begin) << " s lost: " << tr.lost_reason;
    }
    result->frames.push_back(rec);

    while (next_snap < snaps.size() && t >= t_begin + SecToNs(snaps[next_snap])) {
      SnapshotData sd;
      sd.at_s = snaps[next_snap];
      sd.t_ns = t;
      sd.T_world_cam = tr.ok ? T_solved : T_init;
      sd.map = &map;
      sd.ts = ts_img;
      sd.em = em_img ? em_img : em->Build(t);
      sd.cam = &cam;
      EVTRACK_RETURN_IF_ERROR(options.on_snapshot(sd));
      ++next_snap;
    }
  }
  bar.Finish();
  for (; next_snap < snaps.size(); ++next_snap)
    LOG(WARNING) << "snapshot at " << snaps[next_snap] << " s not taken: outside the tracked range";

  result->trajectory.SortByTime();
  result->events_left = events_total;
  result->wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  result->processed_s = NsToSec(n_ticks * dt_track);
  result->realtime_factor = result->wall_s > 0 ? result->processed_s / result->wall_s : 0.0;
  result->em_frames = n_em;
  if (n_solved > 0) {
    result->tracker_ms_mean = sum_solve / n_solved;
    result->iterations_mean = sum_iter / n_solved;
    result->degeneracy_ms_mean = sum_deg / n_solved;
    result->frame_ms_mean = sum_frame / n_solved;
  }
  if (n_ts > 0) result->ts_build_ms_mean = sum_ts / n_ts;
  if (n_em > 0) result->em_build_ms_mean = sum_em / n_em;
  return Status::Ok();
}

}  // namespace evtrack
