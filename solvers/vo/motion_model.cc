#include "solvers/vo/motion_model.h"

#include "core/registry.h"
#include "core/status.h"

namespace evtrack {

namespace {

class NoMotionModel : public MotionModel {
 public:
  std::string name() const override { return "none"; }
  SE3 Predict(const PoseHistory& h, const SE3& current, int64_t) const override {
    return h.empty() ? current : h.poses.back().second;
  }
};

// The motion from the history's pose `from` to its newest, scaled to t_ns and
// applied once more from the newest: T_newest Exp(s Log(T_from^-1 T_newest)),
// s = (t_ns - t_newest) / (span_scale (t_newest - t_from)). The history has
// >= 2 poses.
SE3 ExtrapolateFrom(const PoseHistory& h, size_t from, int64_t t_ns, double span_scale = 1.0) {
  const auto& [t1, T1] = h.poses.back();
  const auto& [t0, T0] = h.poses[from];
  const SE3 delta = T0.inverse() * T1;  // body-frame motion over (t0, t1]
  if (t1 - t0 <= 0) return T1 * delta;
  const double s = static_cast<double>(t_ns - t1) / (span_scale * static_cast<double>(t1 - t0));
  return s == 1.0 ? T1 * delta : T1 * SE3::Exp(s * delta.Log());  // s = 1: no Exp / Log
}

class ConstantVelocityModel : public MotionModel {
 public:
  std::string name() const override { return "constant_velocity"; }
  SE3 Predict(const PoseHistory& h, const SE3& current, int64_t t_ns) const override {
    if (h.poses.size() < 2) return h.empty() ? current : h.poses.back().second;
    return ExtrapolateFrom(h, h.poses.size() - 2, t_ns);
  }
};

class SecantVelocityModel : public MotionModel {
 public:
  std::string name() const override { return "secant_velocity"; }
  SE3 Predict(const PoseHistory& h, const SE3& current, int64_t t_ns) const override {
    if (h.poses.size() < 2) return h.empty() ? current : h.poses.back().second;
    // With fewer than kCapacity poses (after a restart) the missing ones count
    // as standing still: the displacement over the poses held is spread over
    // the full history's span, so a pose's error always enters the prediction
    // with the gain 1 + 1 / (kCapacity - 1).
    const double span_scale =
        static_cast<double>(PoseHistory::kCapacity - 1) / static_cast<double>(h.poses.size() - 1);
    return ExtrapolateFrom(h, 0, t_ns, span_scale);
  }
};

using Registry = NamedRegistry<MotionModelFactory>;

// The one list of built-in motion models.
void RegisterBuiltinMotionModels(Registry* r) {
  r->Register("none", [] { return std::make_unique<NoMotionModel>(); });
  r->Register("constant_velocity", [] { return std::make_unique<ConstantVelocityModel>(); });
  r->Register("secant_velocity", [] { return std::make_unique<SecantVelocityModel>(); });
}

Registry& GetRegistry() {
  static Registry r("motion model", RegisterBuiltinMotionModels);
  return r;
}

}  // namespace

void RegisterMotionModel(const std::string& name, MotionModelFactory factory) {
  GetRegistry().Register(name, std::move(factory));
}

std::unique_ptr<MotionModel> CreateMotionModel(const std::string& name) {
  const MotionModelFactory* f = GetRegistry().Find(name);
  if (!f) throw Error(GetRegistry().UnknownMessage(name));
  return (*f)();
}

std::vector<std::string> MotionModelNames() { return GetRegistry().Names(); }

}  // namespace evtrack
