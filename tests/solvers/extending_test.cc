// docs/extending.md's six examples, compiled and run: a representation, a
// policy, a cost, an estimator, a motion model and a map source, each one
// class plus one registration line, then all of them together in one
// Odometry run on a built-in sequence, which must still track.
#include <ceres/dynamic_autodiff_cost_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include "core/eval/trajectory_error.h"
#include "core/io/sequence.h"
#include "core/time.h"
#include "costs/alignment_cost.h"
#include "costs/robust_loss.h"
#include "representations/event_rectifier.h"
#include "representations/image_ops.h"
#include "representations/representation.h"
#include "solvers/gt_map.h"
#include "solvers/point_selection.h"
#include "solvers/representation_policy.h"
#include "solvers/vo/estimator.h"
#include "solvers/vo/map_source.h"
#include "solvers/vo/motion_model.h"
#include "solvers/vo/odometry.h"

namespace evtrack {
namespace {

// 1. A representation: per-pixel counts of the latest events since the last
// build, saturating at `full_at` events, blurred and negated like the EM.
class EventCountImage : public Representation {
 public:
  EventCountImage(const StereoRig& rig, CameraSide side, int full_at)
      : rect_(rig, side),
        blur_(rect_.width(), rect_.height(), 5, 0.0),
        full_at_(full_at),
        count_(static_cast<size_t>(rect_.width()) * rect_.height(), 0.f) {}
  std::string name() const override { return "event_count"; }
  void AddEvents(const EventView& e) override {
    added_ += e.size;
    for (size_t i = 0; i < e.size; ++i)
      if (const int32_t idx = rect_.Index(e.x[i], e.y[i]); idx >= 0) count_[idx] += 1.f;
  }
  std::vector<float> BuildPositive(int64_t) override {
    std::vector<float> out(count_.size());
    for (size_t i = 0; i < out.size(); ++i) out[i] = 255.f * std::min(1.f, count_[i] / full_at_);
    return out;
  }
  std::shared_ptr<const TrackingImage> Build(int64_t t_ns) override {
    const std::vector<float> pos = BuildPositive(t_ns);
    std::fill(count_.begin(), count_.end(), 0.f);  // counts since the last build
    std::vector<float> neg(pos.size());
    blur_.BlurNegative(pos.data(), neg.data());
    return std::make_shared<const TrackingImage>(width(), height(), std::move(neg), rect_.valid_mask(), t_ns);
  }
  uint64_t events_added() const override { return added_; }
  int width() const override { return rect_.width(); }
  int height() const override { return rect_.height(); }

 private:
  EventRectifier rect_;
  GaussianBlurNegative blur_;
  float full_at_;
  std::vector<float> count_;
  uint64_t added_ = 0;
};

// 2. A policy: the EM for the first `warmup` frames, then the TS.
class EmThenTsPolicy : public RepresentationPolicy {
 public:
  explicit EmThenTsPolicy(int warmup) : warmup_(warmup) {}
  std::string name() const override { return "em_then_ts"; }
  RepresentationKind Decide(const FrameContext&) override {
    return ++frames_ <= warmup_ ? RepresentationKind::kEm : RepresentationKind::kTs;
  }
  bool MayUse(RepresentationKind) const override { return true; }

 private:
  int warmup_, frames_ = 0;
};

// 3. A cost: a prior pulling the translation of the pose block toward a
// target, weight w per metre (autodiff; parameter layout of a
// PoseParameterization: rotation_size() entries, then t).
struct TranslationPrior {
  TranslationPrior(const Eigen::Vector3d& target, double w, int rotation_size)
      : target(target), w(w), rs(rotation_size) {}
  template <typename T>
  bool operator()(T const* const* blocks, T* r) const {
    const T* x = blocks[0];
    for (int k = 0; k < 3; ++k) r[k] = T(w) * (x[rs + k] - T(target[k]));
    return true;
  }
  Eigen::Vector3d target;
  double w;
  int rs;
};

// 4. An estimator using that cost: the alignment residuals plus the prior
// toward the predicted translation (a crude motion prior).
class PriorEstimator : public Estimator {
 public:
  PriorEstimator(const TrackerOptions& t, double weight)
      : param_(CreatePoseParameterization(t.parameterization)),
        loss_(CreateLoss(t.loss, t.loss_scale)),
        weight_(weight),
        max_iterations_(t.max_iterations) {}
  std::string name() const override { return "with_prior"; }
  void Estimate(const SemiDenseMap& map, const PinholeCamera& cam, Frame* f) override {
    std::vector<double> x(param_->ambient_size());
    param_->FromPose(f->T_cur_ref_init, x.data());
    ceres::Problem problem(AlignmentProblemOptions());
    AddAlignmentResiduals(*f->image(), cam, f->points_ref, *param_, loss_.get(), AlignmentCostOptions(),
                          x.data(), &problem);
    const int rs = param_->rotation_size();
    const Eigen::Vector3d target(x[rs], x[rs + 1], x[rs + 2]);
    auto* prior =
        new ceres::DynamicAutoDiffCostFunction<TranslationPrior>(new TranslationPrior(target, weight_, rs));
    prior->AddParameterBlock(param_->ambient_size());
    prior->SetNumResiduals(3);
    problem.AddResidualBlock(prior, nullptr, x.data());
    ceres::Solver::Summary summary;
    ceres::Solve(AlignmentSolverOptions(max_iterations_), &problem, &summary);
    f->record.iterations = static_cast<int>(summary.iterations.size()) - 1;
    f->record.termination = ceres::TerminationTypeToString(summary.termination_type);
    f->tracked = summary.IsSolutionUsable();
    f->record.lost = !f->tracked;
    f->T_world_cam = f->tracked ? map.T_world_ref * param_->ToPose(x.data()).inverse() : f->T_world_cam_init;
  }

 private:
  std::unique_ptr<PoseParameterization> param_;
  std::unique_ptr<ceres::LossFunction> loss_;
  double weight_;
  int max_iterations_;
};

// 5. A motion model: half the last relative motion (a damped velocity).
class DampedVelocity : public MotionModel {
 public:
  std::string name() const override { return "damped_velocity"; }
  SE3 Predict(const PoseHistory& h, const SE3& current, int64_t) const override {
    if (h.poses.size() < 2) return h.empty() ? current : h.poses.back().second;
    const SE3& a = h.poses[h.poses.size() - 2].second;
    const SE3& b = h.poses.back().second;
    return b * SE3::Exp(0.5 * (a.inverse() * b).Log());
  }
};

// 6. A map source: the ground-truth map built ONCE and kept (how much does
// a stale map hurt?).
class GtOnceMapSource : public MapSource {
 public:
  explicit GtOnceMapSource(const Sequence& seq) {
    if (!seq.OpenDepth(&depth_).ok()) throw Error(seq.path() + ": gt_once needs ground-truth depth");
    builder_ = std::make_unique<GtMapBuilder>(GtMapOptions(), seq.rig(), seq.groundtruth(), depth_.get());
  }
  std::string name() const override { return "gt_once"; }
  bool uses_ground_truth() const override { return true; }
  double recent_window_s() const override { return GtMapOptions().event_window_s; }
  Status Update(const MapInputs& in, SemiDenseMap* map, MapUpdate* update) override {
    if (done_ || in.t_ns - in.t_start_ns < SecToNs(recent_window_s())) return Status::Ok();
    GtMapRefresh info;
    EVTRACK_RETURN_IF_ERROR(builder_->Refresh(in.t_ns, *in.recent_left, map, &info));
    update->attempted = true;
    update->replaced = done_ = info.replaced;
    return Status::Ok();
  }

 private:
  std::unique_ptr<DepthSource> depth_;
  std::unique_ptr<GtMapBuilder> builder_;
  bool done_ = false;
};

// The six registration lines (in user code: before the first Create*).
void RegisterExamples() {
  static bool once = [] {
    RegisterRepresentation("event_count", [](YamlReader* o, const StereoRig& rig, CameraSide side) {
      double full_at = 2.0;
      if (o) {
        o->Get("full_at", &full_at);
        o->Finish();
      }
      return std::make_unique<EventCountImage>(rig, side, static_cast<int>(full_at));
    });
    RegisterPolicy("em_then_ts", [](YamlReader* o) -> std::unique_ptr<RepresentationPolicy> {
      int warmup = 5;
      if (o) {
        o->Get("warmup", &warmup);
        o->Finish();
      }
      return std::make_unique<EmThenTsPolicy>(warmup);
    });
    RegisterEstimator("with_prior", [](YamlReader* o, const TrackerOptions& t) -> std::unique_ptr<Estimator> {
      double weight = 100.0;
      o->Get("weight", &weight);
      o->Finish();
      return std::make_unique<PriorEstimator>(t, weight);
    });
    RegisterMotionModel("damped_velocity", [] { return std::make_unique<DampedVelocity>(); });
    RegisterMapSource("gt_once", {"gt_once",
                                  [](YamlReader* o) {
                                    o->Finish();
                                    return YAML::Node(YAML::NodeType::Map);
                                  },
                                  [](YamlReader* o, const Sequence& seq) -> std::unique_ptr<MapSource> {
                                    o->Finish();
                                    return std::make_unique<GtOnceMapSource>(seq);
                                  }});
    return true;
  }();
  (void)once;
}

TEST(Extending, EachKindRegistersByNameAndIsFound) {
  RegisterExamples();
  const StereoRig rig = StereoRig::Rectified(346, 260, 200, 173, 130, 0.15);
  EXPECT_EQ(CreateRepresentation("event_count", nullptr, rig)->name(), "event_count");
  EXPECT_EQ(CreatePolicy("em_then_ts", nullptr)->name(), "em_then_ts");
  EXPECT_EQ(CreateMotionModel("damped_velocity")->name(), "damped_velocity");
  YamlReader e = YamlReader::FromString("weight: 10\n");
  EXPECT_EQ(CreateEstimator("with_prior", &e, TrackerOptions())->name(), "with_prior");
  EXPECT_NE(FindMapSource("gt_once"), nullptr);
  // The example cost's Jacobian is exact (autodiff) and its residual as written.
  TranslationPrior prior(Eigen::Vector3d(1, 2, 3), 10.0, 3);
  const double x[6] = {0, 0, 0, 1.5, 2, 2};
  double r[3];
  const double* blocks[] = {x};
  prior(blocks, r);
  EXPECT_DOUBLE_EQ(r[0], 5.0);
  EXPECT_DOUBLE_EQ(r[2], -10.0);
}

TEST(Extending, AllSixTogetherStillTrack) {
  RegisterExamples();
  SequenceOpenOptions so;
  so.duration_s = 1;
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenSequence("simu_office_planar", so, &seq).ok());
  // The policy uses the registered "em" slot; the custom representation is
  // exercised on its own below (a config selects TS/EM by kind).
  const TrackerConfig cfg = TrackerConfig::FromString(
      "policy:\n  name: em_then_ts\n  warmup: 5\n"
      "tracker:\n  motion_model: damped_velocity\n"
      "estimator:\n  name: with_prior\n  weight: 10\n"
      "gt_once: {}\n",
      "extending_test.yaml");
  OdometryOptions oo;
  oo.map_source = "gt_once";
  oo.t_stop_ns = seq->t_begin_ns() + SecToNs(0.3);
  Odometry odo(*seq, cfg, oo);
  ASSERT_TRUE(odo.Open().ok());
  for (;;) {
    int64_t t;
    bool have;
    ASSERT_TRUE(odo.NextTick(&t, &have).ok());
    if (!have) break;
    ASSERT_TRUE(odo.Tick(t).ok());
  }
  odo.Finish();
  const OdometryResult& r = odo.result();
  EXPECT_EQ(r.map_updates, 1);  // built once, kept
  EXPECT_EQ(r.em_frames, 5);    // the warm-up
  EXPECT_GE(r.trajectory.size(), 20u);
  TrajectoryErrors err;
  ASSERT_TRUE(EvaluateTrajectory(*seq->groundtruth(), r.trajectory, TrajectoryEvalOptions(), &err).ok());
  EXPECT_LT(err.ate_rmse_m, 0.02);
  // The representation: an image where events were, blank elsewhere.
  YamlReader ro = YamlReader::FromString("full_at: 1\n");
  auto rep = CreateRepresentation("event_count", &ro, seq->rig());
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
  EventStream ev;
  ASSERT_TRUE(src->ReadUntil(seq->t_begin_ns() + SecToNs(0.05), &ev).ok());
  rep->AddEvents(ev.All());
  const auto img = rep->Build(seq->t_begin_ns() + SecToNs(0.05));
  const auto [mn, mx] = std::minmax_element(img->values().begin(), img->values().end());
  EXPECT_LT(*mn, 60.f);
  EXPECT_GT(*mx, 254.f);
}

}  // namespace
}  // namespace evtrack
