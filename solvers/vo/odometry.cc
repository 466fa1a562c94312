#include "solvers/vo/odometry.h"

#include <glog/logging.h>

#include <algorithm>

#include "core/cpu_time.h"
#include "core/random.h"
#include "core/time.h"
#include "solvers/point_selection.h"
#include "solvers/vo/lag_compensation.h"

namespace evtrack {

Odometry::Odometry(const Sequence& seq, const TrackerConfig& config, const OdometryOptions& options)
    : seq_(seq), config_(config), options_(options), rig_(seq.rig()), analyzer_(config.degeneracy) {
  map_source_name_ =
      options_.map_source.empty() ? config_.pipeline.ResolveMap(seq_.has_depth()) : options_.map_source;
  policy_ = config_.CreatePolicy();
  {
    YamlReader r = config_.RepresentationReader("ts");
    ts_ = CreateRepresentation("ts", &r, rig_, CameraSide::kLeft);
  }
  {
    YamlReader r = config_.RepresentationReader("em");
    em_ = CreateRepresentation("em", &r, rig_, CameraSide::kLeft);
  }
  every_n_ = em_->trigger_every_n_events();
  every_n_grid_ = every_n_ > 0 && em_->every_n_on_rate_grid();
  if (every_n_ > 0 && !policy_->MayUse(RepresentationKind::kEm))
    throw Error(config_.file + ": " +
                KeyError("representations.em.trigger", "every_n ticks on the EM's events, but policy '" +
                                                           policy_->name() + "' never uses the EM"));
  if (!policy_->MayUse(RepresentationKind::kEm) && !options_.always_build_em) em_.reset();
  {
    YamlReader r = config_.MapSourceReader(map_source_name_);
    map_source_ = CreateMapSource(map_source_name_, &r, seq_);
  }
  {
    PipelineOptions p = config_.pipeline;
    if (!options_.reinit.empty()) p.reinit = options_.reinit;
    std::string why;
    if (!p.Check(&why)) throw Error(config_.file + ": " + why);
    if (!p.ResolveReinit(map_source_name_, map_source_->uses_ground_truth(), &reinit_, &why))
      throw Error(why);
  }
  if (map_source_->needs_right_events()) {
    if (!seq_.has_right())
      throw Error(seq_.path() + ": map source '" + map_source_name_ + "' needs right-camera events");
    YamlReader r = config_.RepresentationReader("ts");
    ts_right_ = CreateRepresentation("ts", &r, rig_, CameraSide::kRight);
  }
  motion_ = CreateMotionModel(config_.tracker.motion_model);
  for (const Representation* r : {ts_.get(), em_.get()})
    if (r && LagCompensationInTracker(r->lag_compensation()) && motion_->name() == "none")
      throw Error(config_.file + ": " +
                  KeyError("representations." + r->name() + ".lag_compensation",
                           "needs a motion model that predicts motion (tracker.motion_model: "
                           "secant_velocity or constant_velocity), not 'none'"));
  if (config_.tracker.solver == TrackerSolverName(TrackerSolver::kLean))
    linearizer_ = std::make_unique<Tracker>(config_.tracker);
  {
    YamlReader r = config_.EstimatorReader();
    estimator_ = CreateEstimator(config_.estimator_name, &r, config_.tracker);
  }
  T_rect_raw_ = rig_.T_rect_raw_left();

  const int64_t t_begin = seq_.t_begin_ns();
  t_start_ = options_.t_start_ns >= 0 ? std::max(options_.t_start_ns, t_begin) : t_begin;
  t_stop_ = seq_.t_end_ns();
  if (options_.t_stop_ns >= 0) t_stop_ = std::min(t_stop_, options_.t_stop_ns);
  if (t_stop_ <= t_start_)
    throw Error("empty time range: start " + FormatSec9(t_start_ - t_begin) + " s >= end " +
                FormatSec9(t_stop_ - t_begin) + " s");
  dt_tick_ = SecToNs(1.0 / config_.pipeline.tracking_rate_hz);
}

Odometry::~Odometry() = default;

YAML::Node Odometry::EffectiveConfig() const {
  YAML::Node n = config_.EffectiveYaml(rig_);
  n["estimator"] = estimator_->ToYaml();
  n["representations"]["ts"] = ts_->OptionsYaml();
  if (const YAML::Node m = map_source_->ToYaml(); m.IsMap())
    n[FindMapSource(map_source_name_)->config_block] = m;
  n["pipeline"]["map"] = map_source_name_;
  n["pipeline"]["reinit"] = ReinitModeName(reinit_);
  return n;
}

Status Odometry::ReadLeftUntil(int64_t t_end_exclusive) {
  if (t_end_exclusive <= read_left_until_) return Status::Ok();
  chunk_.Clear();
  EVTRACK_RETURN_IF_ERROR(left_->ReadUntil(t_end_exclusive, &chunk_));
  pending_left_.Append(chunk_.All());
  read_left_until_ = t_end_exclusive;
  return Status::Ok();
}

Status Odometry::Feed(int64_t t_ns) {
  EVTRACK_RETURN_IF_ERROR(ReadLeftUntil(t_ns + 1));
  const size_t n = pending_left_.UpperBound(t_ns);
  if (n > 0) {
    const EventView v = pending_left_.SliceIndex(0, n);
    ts_->AddEvents(v);
    if (em_) em_->AddEvents(v);
    recent_left_.Append(v);
    result_.events_left += n;
    pending_left_.EraseBefore(t_ns + 1);
  }
  if (ts_right_) {
    chunk_.Clear();
    EVTRACK_RETURN_IF_ERROR(right_->ReadUntil(t_ns + 1, &chunk_));
    if (!chunk_.empty()) {
      ts_right_->AddEvents(chunk_.All());
      recent_right_.Append(chunk_.All());
      result_.events_right += chunk_.size();
    }
  }
  return Status::Ok();
}

Status Odometry::Open() {
  EVTRACK_RETURN_IF_ERROR(seq_.OpenEvents(CameraSide::kLeft, &left_));
  if (ts_right_) EVTRACK_RETURN_IF_ERROR(seq_.OpenEvents(CameraSide::kRight, &right_));
  read_left_until_ = seq_.t_begin_ns();
  // Events before the start warm the representations up.
  const int64_t chunk_ns = std::max<int64_t>(1, SecToNs(options_.event_chunk_s));
  for (int64_t t = seq_.t_begin_ns(); t < t_start_;) {
    t = std::min(t_start_, t + chunk_ns);
    EVTRACK_RETURN_IF_ERROR(Feed(t));
  }
  t_last_tick_ = t_start_;
  return Status::Ok();
}

Status Odometry::NextTick(int64_t* t_ns, bool* have) {
  *have = false;
  if (every_n_ == 0) {
    const int64_t t = t_start_ + (k_ + 1) * dt_tick_;
    *t_ns = t;
    *have = t <= t_stop_;
    return Status::Ok();
  }
  if (every_n_grid_) {
    // On the tracking-rate grid: the first grid time after the last tick with
    // >= N raw left events in (last tick, t] (pending_left_ holds the events
    // after the last tick), as the original's check inside its 100 Hz loop.
    for (int64_t g = (t_last_tick_ - t_start_) / dt_tick_ + 1;; ++g) {
      const int64_t t = t_start_ + g * dt_tick_;
      if (t > t_stop_) return Status::Ok();
      EVTRACK_RETURN_IF_ERROR(ReadLeftUntil(t + 1));
      if (pending_left_.UpperBound(t) >= every_n_) {
        *t_ns = t;
        *have = true;
        return Status::Ok();
      }
    }
  }
  // Event-driven: the stamp of the N-th raw left event after the last tick.
  const int64_t chunk_ns = std::max<int64_t>(1, SecToNs(options_.event_chunk_s));
  while (pending_left_.size() < every_n_ && !left_->Done() && read_left_until_ <= t_stop_)
    EVTRACK_RETURN_IF_ERROR(ReadLeftUntil(read_left_until_ + chunk_ns));
  if (pending_left_.size() < every_n_) return Status::Ok();
  const int64_t t = pending_left_[every_n_ - 1].t_ns;
  *t_ns = t;
  *have = t <= t_stop_ && t > t_last_tick_;
  return Status::Ok();
}

Status Odometry::Tick(int64_t t, const Frame** frame_out) {
  if (frame_out) *frame_out = nullptr;
  CHECK_GT(t, t_last_tick_) << "ticks must move forward in time";
  ++k_;
  t_last_tick_ = t;
  EVTRACK_RETURN_IF_ERROR(Feed(t));
  recent_left_.EraseBefore(t - SecToNs(map_source_->recent_window_s()));
  if (ts_right_) recent_right_.EraseBefore(t - SecToNs(map_source_->recent_window_s()));

  // Before the first frame the pose follows ground truth (the gauge), or is
  // the identity for an input without any.
  const Trajectory* gt = seq_.groundtruth();
  bool have_pose = started_;
  if (!started_) {
    SE3 T_gt_raw;
    if (gt && !gt->empty()) {
      have_pose = gt->Interpolate(t, &T_gt_raw);
      if (have_pose) T_world_cam_ = T_gt_raw * T_rect_raw_.inverse();
    } else {
      have_pose = true;
      T_world_cam_ = SE3();
    }
  }

  // Map.
  MapInputs in;
  in.t_ns = t;
  in.t_start_ns = t_start_;
  in.seq = &seq_;
  in.rig = &rig_;
  in.ts_left = ts_.get();
  in.ts_right = ts_right_.get();
  in.recent_left = &recent_left_;
  in.recent_right = ts_right_ ? &recent_right_ : nullptr;
  in.tracked = &tracked_rect_;
  in.have_pose = have_pose;
  in.T_world_cam = T_world_cam_;
  in.tracking_lost = waiting_;
  MapUpdate mu;
  EVTRACK_RETURN_IF_ERROR(map_source_->Update(in, &map_, &mu));
  if (mu.attempted) {
    sum_map_ += mu.map_ms;
    ++n_map_;
  }
  if (mu.replaced) {
    have_map_ = true;
    ++result_.map_updates;
  } else if (mu.attempted) {
    ++result_.map_updates_kept;
    VLOG(1) << "map update at " << FormatSec9(t - seq_.t_begin_ns())
            << " s kept the previous map: " << mu.why_kept;
  }
  if (!have_map_ || !have_pose) return Status::Ok();
  if (!started_) {
    started_ = true;
    history_.Clear();
    history_.Push(t, T_world_cam_);
  }
  if (waiting_ && mu.replaced) {
    SE3 T_gt_raw;
    if (reinit_ == ReinitMode::kMap) {
      waiting_ = false;  // hold the pose, track on against the new map
    } else if (gt && gt->Interpolate(t, &T_gt_raw)) {
      waiting_ = false;
      T_world_cam_ = T_gt_raw * T_rect_raw_.inverse();
    }
    if (!waiting_) {
      history_.Clear();
      history_.Push(t, T_world_cam_);
      estimator_->Reset();
    }
  }

  Frame& f = frame_;
  f = Frame();
  f.t_ns = t;
  f.index = k_;
  FrameRecord& rec = f.record;
  rec.t_ns = t;
  rec.points_map = static_cast<int>(map_.size());
  rec.lambda_mode = LambdaModeName(policy_->lambda_mode());
  rec.map_updated = mu.replaced;
  rec.map_ms = mu.map_ms;
  if (waiting_) {
    rec.lost = true;
    rec.lost_reason = "waiting for a map refresh";
    rec.termination = "not_solved";
    rec.T_world_cam = T_world_cam_ * T_rect_raw_;
    rec.stamp_ns = t;
    f.T_world_cam = f.T_world_cam_init = T_world_cam_;
    result_.frames.push_back(rec);
    ++result_.lost_frames;
    events_at_last_frame_ = result_.events_left;
    if (frame_out) *frame_out = &f;
    return Status::Ok();
  }

  f.T_world_cam_init = motion_->Predict(history_, T_world_cam_, t);
  CpuTimer timer;
  f.ts = ts_->Build(t);
  rec.ts_build_ms = timer.ElapsedMs();
  timer.Restart();
  const bool whole_map = config_.tracker.point_pool == "whole_map";
  SelectMapPoints(map_, f.T_world_cam_init, rig_.rectified, *f.ts, config_.tracker.max_points,
                  MixSeed(options_.seed, static_cast<uint64_t>(k_)), &f.points_ref, &f.T_cur_ref_init,
                  whole_map);
  // Lag compensation (solvers/vo/lag_compensation.h): the camera's motion
  // per second, the secant over the tracked poses of the history.
  const Vector6d xi_per_s = LagTwistFromHistory(history_);
  const bool em_compensates = em_ && LagCompensationInTracker(em_->lag_compensation());
  const bool ts_compensates = LagCompensationInTracker(ts_->lag_compensation());
  if (em_compensates || ts_compensates) points_uncompensated_ = f.points_ref;
  LagCompensation lag_mode = ts_->lag_compensation();
  LagCompensationResult lag =
      CompensateLag(lag_mode, *ts_, *f.ts, rig_.rectified, f.T_cur_ref_init, xi_per_s, &f.points_ref);
  double select_ms = timer.ElapsedMs();
  timer.Restart();
  DegeneracyResult deg;
  if (linearizer_) {
    // Lambda for free: the lean solve's first normal equations carry the
    // degeneracy check's per-batch terms.
    auto ne = std::make_shared<AlignmentNormalEquations>();
    linearizer_->Linearize(*f.ts, rig_.rectified, f.points_ref, f.T_cur_ref_init, analyzer_.batch_size(),
                           ne.get());
    deg = DegeneracyFromBatches(ne->H_canonical_batches, analyzer_.batch_size(),
                                static_cast<int>(f.points_ref.size()), ne->points_valid);
    f.ts_linearization = std::move(ne);
  } else {
    deg = analyzer_.Analyze(*f.ts, rig_.rectified, f.points_ref, f.T_cur_ref_init);
  }
  rec.degeneracy_ms = timer.ElapsedMs();
  rec.lambda_canonical = deg.lambda_canonical;
  rec.lambda_esvo = deg.lambda_esvo;
  rec.lambda = deg.Lambda(policy_->lambda_mode());
  if (policy_->lambda_mode() == LambdaMode::kEsvoLiteral) {
    analyzer_.AnalyzeEsvoLiteral(*f.ts, rig_.rectified, f.points_ref, f.T_cur_ref_init, &deg);
    rec.lambda =
        EsvoLiteralReportedLambda(deg.esvo_literal_batch_minima, policy_->lambda_threshold_or_none());
    rec.degeneracy_ms = timer.ElapsedMs();
  }

  FrameContext ctx;
  ctx.t_ns = t;
  ctx.frame_index = static_cast<int>(k_);
  ctx.lambda_canonical = deg.lambda_canonical;
  ctx.lambda_esvo = deg.lambda_esvo;
  ctx.lambda_esvo_literal_min = deg.lambda_esvo_literal_min;
  ctx.events_total = result_.events_left;
  ctx.events_since_last_frame = result_.events_left - events_at_last_frame_;
  ctx.has_previous = has_prev_decision_;
  ctx.previous = prev_decision_;
  f.kind = policy_->Decide(ctx);
  has_prev_decision_ = true;
  prev_decision_ = f.kind;
  events_at_last_frame_ = result_.events_left;
  if (f.kind == RepresentationKind::kEm) {
    CHECK(em_) << "policy '" << policy_->name() << "' chose EM but declared it never would";
    timer.Restart();
    f.em = em_->Build(t);
    rec.em_build_ms = timer.ElapsedMs();
    const bool resample = policy_->resample_on_switch() && policy_->MayUse(RepresentationKind::kTs);
    if (resample) {
      // A new sample for the EM problem (its own seed stream), as the original's TSEM.
      timer.Restart();
      SelectMapPoints(map_, f.T_world_cam_init, rig_.rectified, *f.em, config_.tracker.max_points,
                      MixSeed(MixSeed(options_.seed, static_cast<uint64_t>(k_)), 0x454d),  // "EM"
                      &f.points_ref, &f.T_cur_ref_init, whole_map);
      select_ms += timer.ElapsedMs();
    }
    if (ts_compensates || em_compensates) {
      // The EM's own lag (the TS's compensation does not apply to it).
      timer.Restart();
      if (!resample) f.points_ref = points_uncompensated_;
      lag_mode = em_->lag_compensation();
      lag = CompensateLag(lag_mode, *em_, *f.em, rig_.rectified, f.T_cur_ref_init, xi_per_s, &f.points_ref);
      select_ms += timer.ElapsedMs();
    }
  }
  rec.representation = RepresentationKindName(f.kind);
  rec.solve_ms = select_ms;
  estimator_->Estimate(map_, rig_.rectified, &f);
  if (f.tracked && LagCompensationMeasuresAge(lag_mode)) {
    // predict_age: the lag read off the TS's clock where the solved pose puts
    // the points (T_world_ref = T_world_cam_init T_cur_ref_init).
    timer.Restart();
    const SE3 T_cur_ref = f.T_world_cam.inverse() * f.T_world_cam_init * f.T_cur_ref_init;
    lag = MeasureLag(*ts_, *f.image(), rig_.rectified, T_cur_ref, xi_per_s, f.points_ref, t);
    rec.solve_ms += timer.ElapsedMs();
  }

  ++n_solved_;
  sum_solve_ += rec.solve_ms;
  sum_iter_ += rec.iterations;
  sum_ts_ += rec.ts_build_ms;
  ++n_ts_;
  sum_deg_ += rec.degeneracy_ms;
  if (f.kind == RepresentationKind::kEm) {
    sum_em_ += rec.em_build_ms;
    ++result_.em_frames;
  }
  sum_frame_ += rec.ts_build_ms + rec.em_build_ms + rec.degeneracy_ms + rec.solve_ms;

  // lag_compensation predict: the solved pose is the camera at t - lag; the
  // output is predicted to t, the loop (history, next prediction) keeps it.
  SE3 T_world_cam_out = f.T_world_cam;
  if (f.tracked && LagCompensationPredicts(lag_mode) && lag.points_moved > 0)
    T_world_cam_out = f.T_world_cam * SE3::Exp(lag.lag_median_s * xi_per_s);
  if (f.tracked) {
    T_world_cam_ = f.T_world_cam;
    history_.Push(t, T_world_cam_);
    const int64_t stamp = f.image()->t_ns();
    result_.trajectory.Append(stamp, T_world_cam_out * T_rect_raw_);
    if (tracked_rect_.empty() || stamp > tracked_rect_.t_end_ns())
      tracked_rect_.Append(stamp, T_world_cam_out);
  } else {
    ++result_.lost_frames;
    waiting_ = true;
    estimator_->Reset();
    f.T_world_cam = T_world_cam_;  // the held pose
    VLOG(1) << "frame at " << FormatSec9(t - seq_.t_begin_ns()) << " s lost: " << rec.lost_reason;
  }
  rec.T_world_cam = (f.tracked ? T_world_cam_out : f.T_world_cam) * T_rect_raw_;
  rec.stamp_ns = f.image()->t_ns();
  result_.frames.push_back(rec);
  if (frame_out) *frame_out = &f;
  return Status::Ok();
}

void Odometry::Finish() {
  result_.trajectory.SortByTime();
  if (n_solved_ > 0) {
    result_.tracker_ms_mean = sum_solve_ / n_solved_;
    result_.iterations_mean = sum_iter_ / n_solved_;
    result_.degeneracy_ms_mean = sum_deg_ / n_solved_;
    result_.frame_ms_mean = sum_frame_ / n_solved_;
  }
  if (n_ts_ > 0) result_.ts_build_ms_mean = sum_ts_ / n_ts_;
  if (result_.em_frames > 0) result_.em_build_ms_mean = sum_em_ / result_.em_frames;
  if (n_map_ > 0) result_.map_ms_mean = sum_map_ / n_map_;
}

}  // namespace evtrack
