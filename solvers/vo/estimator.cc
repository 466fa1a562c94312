#include "solvers/vo/estimator.h"

#include "core/registry.h"
#include "solvers/window/sliding_window.h"

namespace evtrack {

YAML::Node Estimator::ToYaml() const {
  YAML::Node n;
  n["name"] = name();
  return n;
}

void PerFrameEstimator::Estimate(const SemiDenseMap& map, const PinholeCamera& cam, Frame* frame) {
  const AlignmentNormalEquations* first =
      frame->kind == RepresentationKind::kTs ? frame->ts_linearization.get() : nullptr;
  const TrackResult tr =
      tracker_.Solve(*frame->image(), cam, frame->points_ref, frame->T_cur_ref_init, first);
  FrameRecord& rec = frame->record;
  rec.iterations = tr.record.iterations;
  rec.cost_initial = tr.record.cost_initial;
  rec.cost_final = tr.record.cost_final;
  rec.points_sampled = tr.record.points_sampled;
  rec.points_valid = tr.record.points_valid;
  rec.points_inlier = tr.record.points_inlier;
  rec.solve_ms += tr.record.solve_ms;
  rec.termination = tr.record.termination;
  rec.lost = !tr.ok;
  rec.lost_reason = tr.lost_reason;
  frame->tracked = tr.ok;
  frame->T_world_cam = tr.ok ? map.T_world_ref * tr.T_cur_ref.inverse() : frame->T_world_cam_init;
}

namespace {

using Registry = NamedRegistry<EstimatorFactory>;

// The one list of built-in estimators.
void RegisterBuiltinEstimators(Registry* r) {
  r->Register("per_frame", [](YamlReader* o, const TrackerOptions& tracker) -> std::unique_ptr<Estimator> {
    if (o) o->Finish();
    return std::make_unique<PerFrameEstimator>(tracker);
  });
  r->Register(
      "sliding_window", [](YamlReader* o, const TrackerOptions& tracker) -> std::unique_ptr<Estimator> {
        SlidingWindowOptions w;
        if (o) {
          ReadFields(*o, &w);
          CheckOrThrow(w, o->file());
          if (tracker.solver != TrackerSolverName(TrackerSolver::kCeres) &&
              tracker.solver != TrackerSolverName(TrackerSolver::kLean))
            throw Error(
                o->file() + ": " +
                KeyError("tracker.solver", "estimator sliding_window solves with 'ceres' or 'lean', got '" +
                                               tracker.solver + "'"));
        }
        return std::make_unique<SlidingWindowEstimator>(w, tracker);
      });
}

Registry& GetRegistry() {
  static Registry r("estimator", RegisterBuiltinEstimators);
  return r;
}

}  // namespace

void RegisterEstimator(const std::string& name, EstimatorFactory factory) {
  GetRegistry().Register(name, std::move(factory));
}

std::unique_ptr<Estimator> CreateEstimator(const std::string& name, YamlReader* options,
                                           const TrackerOptions& tracker) {
  const EstimatorFactory* f = GetRegistry().Find(name);
  if (!f) {
    if (options) options->Fail("name", GetRegistry().UnknownMessage(name));
    throw Error(GetRegistry().UnknownMessage(name));
  }
  return (*f)(options, tracker);
}

std::vector<std::string> EstimatorNames() { return GetRegistry().Names(); }

}  // namespace evtrack
