// The Odometry class driven directly (no binary): a fake sequence (random
// events, known ground truth, no depth), a fake map source and a scripted
// estimator registered by name from the test, the built-in motion models.
#include "solvers/vo/odometry.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "core/time.h"

namespace evtrack {
namespace {

constexpr int64_t kT0 = 1'000'000'000'000LL;  // 1000 s
const int64_t kDuration = SecToNs(1.0);

SE3 GroundTruthAt(int64_t t) {  // raw left camera, moving along x at 0.5 m/s
  return SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.5 * NsToSec(t - kT0), 0.0, 0.0));
}

class VectorEventSource : public EventSource {
 public:
  explicit VectorEventSource(const EventStream* events) : events_(events) {}
  Status ReadUntil(int64_t t_end, EventStream* out) override {
    const size_t end = events_->LowerBound(t_end);
    if (end > next_) out->Append(events_->SliceIndex(next_, end));
    next_ = std::max(next_, end);
    return Status::Ok();
  }
  bool Done() const override { return next_ >= events_->size(); }

 private:
  const EventStream* events_;
  size_t next_ = 0;
};

class FakeSequence : public Sequence {
 public:
  FakeSequence() : rig_(StereoRig::Rectified(346, 260, 200, 173, 130, 0.15)) {
    rig_.events_rectified = true;
    std::mt19937_64 rng(7);
    for (int side = 0; side < 2; ++side) {
      EventStream& e = events_[side];
      for (int64_t t = kT0; t < kT0 + kDuration; t += 10'000)  // 100 k events/s
        e.Append(static_cast<uint16_t>(rng() % 346), static_cast<uint16_t>(rng() % 260), t,
                 static_cast<uint8_t>(rng() % 2));
    }
    for (int64_t t = kT0; t <= kT0 + kDuration; t += SecToNs(0.005)) gt_.Append(t, GroundTruthAt(t));
  }
  std::string name() const override { return "fake"; }
  std::string format() const override { return "test"; }
  std::string path() const override { return "<fake>"; }
  const StereoRig& rig() const override { return rig_; }
  int64_t t_begin_ns() const override { return kT0; }
  int64_t t_end_ns() const override { return kT0 + kDuration; }
  Status OpenEvents(CameraSide side, std::unique_ptr<EventSource>* out) const override {
    *out = std::make_unique<VectorEventSource>(&events_[side == CameraSide::kLeft ? 0 : 1]);
    return Status::Ok();
  }
  const Trajectory* groundtruth() const override { return &gt_; }
  uint64_t left_events() const { return events_[0].size(); }

 private:
  StereoRig rig_;
  EventStream events_[2];
  Trajectory gt_;
};

// Fake map source "test_map": a new map every 1 / rate_hz (the first at the
// first tick), ten points in front of the current pose; records what it saw.
struct MapLog {
  std::vector<int64_t> updates;
  std::vector<bool> lost_flags;
  bool saw_right = false;
};
MapLog* g_map_log = nullptr;

class TestMapSource : public MapSource {
 public:
  TestMapSource(double rate_hz, bool right, bool gt) : dt_(SecToNs(1.0 / rate_hz)), right_(right), gt_(gt) {}
  std::string name() const override { return "test_map"; }
  bool uses_ground_truth() const override { return gt_; }
  bool needs_right_events() const override { return right_; }
  double recent_window_s() const override { return 0.01; }
  Status Update(const MapInputs& in, SemiDenseMap* map, MapUpdate* update) override {
    if (g_map_log) g_map_log->lost_flags.push_back(in.tracking_lost);
    if (right_ && g_map_log)
      g_map_log->saw_right = in.ts_right != nullptr && in.recent_right && !in.recent_right->empty();
    if (have_ && in.t_ns - last_ < dt_) return Status::Ok();
    update->attempted = update->replaced = true;
    map->points.assign(10, MapPoint());
    for (int i = 0; i < 10; ++i) map->points[i].p_world = in.T_world_cam * Eigen::Vector3d(0.1 * i, 0, 2);
    map->T_world_ref = in.T_world_cam;
    map->t_ns = in.t_ns;
    last_ = in.t_ns;
    have_ = true;
    if (g_map_log) g_map_log->updates.push_back(in.t_ns);
    return Status::Ok();
  }

 private:
  int64_t dt_, last_ = 0;
  bool have_ = false, right_, gt_;
};

// Scripted estimator "test_scripted": the pose is the prediction moved by
// `step_m` along x (a constant velocity the motion model can learn), lost
// at the listed tick indices; records every prediction it was given.
std::vector<std::pair<int64_t, SE3>>* g_inits = nullptr;

class ScriptedEstimator : public Estimator {
 public:
  ScriptedEstimator(double step_m, std::vector<int> lose_at)
      : step_m_(step_m), lose_(lose_at.begin(), lose_at.end()) {}
  std::string name() const override { return "test_scripted"; }
  void Estimate(const SemiDenseMap&, const PinholeCamera&, Frame* f) override {
    if (g_inits) g_inits->push_back({f->index, f->T_world_cam_init});
    f->record.termination = "scripted";
    if (lose_.count(static_cast<int>(f->index))) {
      f->tracked = false;
      f->record.lost = true;
      f->record.lost_reason = "scripted loss";
      f->T_world_cam = f->T_world_cam_init;
      return;
    }
    f->tracked = true;
    f->T_world_cam =
        f->T_world_cam_init * SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(step_m_, 0, 0));
  }
  void Reset() override { ++resets; }
  int resets = 0;

 private:
  double step_m_;
  std::set<int> lose_;
};

void RegisterFakesOnce() {
  static bool done = false;
  if (done) return;
  done = true;
  RegisterMapSource("test_map", {"test_map",
                                 [](YamlReader* o) {
                                   double rate = 10;
                                   bool right = false, gt = false;
                                   o->Get("rate_hz", &rate);
                                   o->Get("right", &right);
                                   o->Get("from_ground_truth", &gt);
                                   o->Finish();
                                   YAML::Node n;
                                   n["from_ground_truth"] = gt;
                                   n["rate_hz"] = rate;
                                   n["right"] = right;
                                   return n;
                                 },
                                 [](YamlReader* o, const Sequence&) -> std::unique_ptr<MapSource> {
                                   double rate = 10;
                                   bool right = false, gt = false;
                                   o->Get("rate_hz", &rate);
                                   o->Get("right", &right);
                                   o->Get("from_ground_truth", &gt);
                                   o->Finish();
                                   return std::make_unique<TestMapSource>(rate, right, gt);
                                 }});
  RegisterEstimator("test_scripted", [](YamlReader* o, const TrackerOptions&) -> std::unique_ptr<Estimator> {
    double step = 0.001;
    std::vector<int> lose;
    o->Get("step_m", &step);
    o->Get("lose_at", &lose);
    o->Finish();
    return std::make_unique<ScriptedEstimator>(step, lose);
  });
}

TrackerConfig Config(const std::string& extra, const std::string& motion = "constant_velocity") {
  RegisterFakesOnce();
  return TrackerConfig::FromString("tracker:\n  motion_model: " + motion + "\n" + extra,
                                   "odometry_test.yaml");
}

struct OdoRun {
  OdometryResult result;
  std::vector<std::pair<int64_t, SE3>> inits;
  MapLog log;
};

OdoRun RunAll(const Sequence& seq, const TrackerConfig& cfg, const std::string& reinit = "") {
  OdoRun run;
  g_inits = &run.inits;
  g_map_log = &run.log;
  OdometryOptions oo;
  oo.map_source = "test_map";
  oo.reinit = reinit;
  Odometry odo(seq, cfg, oo);
  EXPECT_TRUE(odo.Open().ok());
  for (;;) {
    int64_t t;
    bool have;
    EXPECT_TRUE(odo.NextTick(&t, &have).ok());
    if (!have) break;
    EXPECT_TRUE(odo.Tick(t).ok());
  }
  odo.Finish();
  run.result = odo.result();
  g_inits = nullptr;
  g_map_log = nullptr;
  return run;
}

const std::string kScripted = "estimator:\n  name: test_scripted\n  step_m: 0.002\n";

TEST(Odometry, MapRefreshAtTheSourcesRateAndFramesAfterTheFirstMap) {
  FakeSequence seq;
  const OdoRun r = RunAll(seq, Config(kScripted + "test_map:\n  rate_hz: 10\n"));
  // 100 ticks (10 ms apart) over 1 s; a map at the first tick and every 100 ms.
  EXPECT_EQ(r.result.map_updates, 10);
  ASSERT_EQ(r.result.frames.size(), 100u);
  EXPECT_EQ(r.result.lost_frames, 0);
  EXPECT_EQ(r.result.trajectory.size(), 100u);
  int updated = 0;
  for (const FrameRecord& f : r.result.frames) updated += f.map_updated ? 1 : 0;
  EXPECT_EQ(updated, 10);
  EXPECT_EQ(r.result.events_left, seq.left_events());
  EXPECT_EQ(r.result.events_right, 0u);  // the source did not ask for them
}

TEST(Odometry, FirstPoseFromGroundTruthThenConstantVelocity) {
  FakeSequence seq;
  const OdoRun r = RunAll(seq, Config(kScripted));
  ASSERT_GE(r.inits.size(), 4u);
  // First frame: ground truth at the tick (the gauge).
  const int64_t t1 = kT0 + SecToNs(0.01);
  EXPECT_LT((r.inits[0].second.translation() - GroundTruthAt(t1).translation()).norm(), 1e-12);
  // Each tracked pose is prediction + 2 mm; constant velocity predicts the
  // last step again: init_k = T_{k-1} * (T_{k-2}^-1 T_{k-1}), where the
  // history starts with the start pose (ground truth at tick 1).
  const SE3 step(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.002, 0, 0));
  for (size_t k = 1; k < 5; ++k) {
    const SE3 T1 = r.inits[k - 1].second * step;
    const SE3 T0 = k == 1 ? r.inits[0].second : r.inits[k - 2].second * step;
    const SE3 expect = T1 * (T0.inverse() * T1);
    EXPECT_LT((r.inits[k].second.translation() - expect.translation()).norm(), 1e-12) << k;
  }
  EXPECT_NEAR(r.inits[1].second.translation().x() - r.inits[0].second.translation().x(), 0.004, 1e-12);
}

TEST(Odometry, MotionModelNoneStartsFromTheLastPose) {
  FakeSequence seq;
  const OdoRun r = RunAll(seq, Config(kScripted, "none"));
  ASSERT_GE(r.inits.size(), 3u);
  for (size_t k = 1; k < 3; ++k)
    EXPECT_NEAR(r.inits[k].second.translation().x() - r.inits[k - 1].second.translation().x(), 0.002, 1e-12);
}

TEST(Odometry, ReinitGtRestartsFromGroundTruthAtTheNextMap) {
  FakeSequence seq;
  // Lost at tick 15; maps at ticks 1, 11, 21, ...: ticks 16..20 wait.
  // A fake source that declares itself built from ground truth (as gt is).
  const OdoRun r =
      RunAll(seq, Config(kScripted + "  lose_at: [15]\ntest_map:\n  from_ground_truth: true\n"), "gt");
  EXPECT_EQ(r.result.lost_frames, 1 + 5);
  for (int k = 16; k <= 20; ++k) {
    const FrameRecord& f = r.result.frames[k - 1];
    EXPECT_TRUE(f.lost) << k;
    EXPECT_EQ(f.lost_reason, "waiting for a map refresh");
  }
  // The held pose is reported for the waiting frames: the pose of tick 14.
  const SE3 held = r.result.frames[13].T_world_cam;
  EXPECT_LT((r.result.frames[17].T_world_cam.translation() - held.translation()).norm(), 1e-12);
  // Tick 21: a new map, restart from ground truth, no velocity from before.
  const auto it = std::find_if(r.inits.begin(), r.inits.end(), [](const auto& p) { return p.first == 21; });
  ASSERT_NE(it, r.inits.end());
  EXPECT_LT((it->second.translation() - GroundTruthAt(kT0 + SecToNs(0.21)).translation()).norm(), 1e-12);
  EXPECT_EQ(r.result.trajectory.size(), 100u - 6u);
}

TEST(Odometry, ReinitMapHoldsThePoseAndNeverReadsGroundTruthAgain) {
  FakeSequence seq;
  const OdoRun r = RunAll(seq, Config(kScripted + "  lose_at: [15]\n"), "map");
  EXPECT_EQ(r.result.lost_frames, 6);
  const SE3 held = r.result.frames[13].T_world_cam;  // tick 14, the last tracked pose
  const auto it = std::find_if(r.inits.begin(), r.inits.end(), [](const auto& p) { return p.first == 21; });
  ASSERT_NE(it, r.inits.end());
  EXPECT_LT((it->second.translation() - held.translation()).norm(), 1e-12);
  EXPECT_GT((it->second.translation() - GroundTruthAt(kT0 + SecToNs(0.21)).translation()).norm(), 1e-3);
  // The source was told the track was lost while the odometry waited.
  int lost_ticks = 0;
  for (bool b : r.log.lost_flags) lost_ticks += b ? 1 : 0;
  EXPECT_EQ(lost_ticks, 6);  // ticks 16..21 (21 is the one that brings the new map)
}

TEST(Odometry, ReinitGtNeedsTheGroundTruthMap) {
  FakeSequence seq;
  OdometryOptions oo;
  oo.map_source = "test_map";
  oo.reinit = "gt";
  try {
    Odometry odo(seq, Config(kScripted), oo);
    ADD_FAILURE() << "accepted --reinit gt with a map source other than gt";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("reinit gt"), std::string::npos) << e.what();
  }
}

TEST(Odometry, RightEventsOnlyWhenTheSourceAsks) {
  FakeSequence seq;
  const OdoRun r = RunAll(seq, Config(kScripted + "test_map:\n  right: true\n"));
  EXPECT_TRUE(r.log.saw_right);
  EXPECT_GT(r.result.events_right, 0u);
}

TEST(Odometry, EveryNTicksOnEvents) {
  FakeSequence seq;
  const OdoRun r =
      RunAll(seq, Config(kScripted + "policy:\n  name: em\nrepresentations:\n  em:\n    num_events: 2000\n"
                                     "    trigger: every_n\n"));
  // 100 k left events, one tick per 2000: 50 ticks, all recorded (the map comes at the first).
  EXPECT_NEAR(static_cast<double>(r.result.frames.size()), seq.left_events() / 2000.0, 1.0);
  EXPECT_EQ(r.result.em_frames, static_cast<int>(r.result.frames.size()));
}

// em.every_n_check: tracking_rate checks for N new events only on the
// 100 Hz grid (the original's loop), so 500 new events every 5 ms still give
// one tick per 10 ms, each on the grid; with `event` (the default) a tick at
// every 500th event: twice as many.
TEST(Odometry, EveryNCheckedOnTheTrackingRateGridIsCapped) {
  FakeSequence seq;
  const std::string em = kScripted +
                         "policy:\n  name: em\nrepresentations:\n  em:\n    num_events: 500\n"
                         "    trigger: every_n\n";
  const OdoRun by_event = RunAll(seq, Config(em));
  const OdoRun on_grid = RunAll(seq, Config(em + "    every_n_check: tracking_rate\n"));
  EXPECT_NEAR(static_cast<double>(by_event.result.frames.size()), seq.left_events() / 500.0, 1.0);
  EXPECT_NEAR(static_cast<double>(on_grid.result.frames.size()), 100.0, 1.0);
  for (const FrameRecord& r : on_grid.result.frames) ASSERT_EQ((r.t_ns - kT0) % SecToNs(0.01), 0) << r.t_ns;
  // Where N new events take longer than a grid step, the grid time after the
  // N-th: 2000 events arrive in 20 ms, so one tick per 20 ms (50 in 1 s).
  const OdoRun slow = RunAll(seq, Config(kScripted + "policy:\n  name: em\nrepresentations:\n  em:\n"
                                                     "    num_events: 2000\n    trigger: every_n\n"
                                                     "    every_n_check: tracking_rate\n"));
  EXPECT_NEAR(static_cast<double>(slow.result.frames.size()), 50.0, 1.0);
  for (size_t i = 1; i < slow.result.frames.size(); ++i)
    ASSERT_EQ(slow.result.frames[i].t_ns - slow.result.frames[i - 1].t_ns, SecToNs(0.02)) << i;
}

TEST(Odometry, EveryNCheckMustBeEventOrTrackingRate) {
  FakeSequence seq;
  try {
    OdometryOptions oo;
    oo.map_source = "test_map";
    Odometry odo(seq, Config("representations:\n  em:\n    every_n_check: sometimes\n"), oo);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("every_n_check"), std::string::npos) << e.what();
  }
}

TEST(Odometry, EveryNWithAPolicyThatNeverUsesTheEmIsAnError) {
  FakeSequence seq;
  OdometryOptions oo;
  oo.map_source = "test_map";
  try {
    Odometry odo(seq, Config("representations:\n  em:\n    trigger: every_n\n"), oo);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("key 'representations.em.trigger'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evtrack
