#include "costs/robust_loss.h"

#include <cmath>
#include <functional>
#include <map>

#include "core/status.h"

namespace evtrack {
namespace {

using Factory = std::function<std::unique_ptr<ceres::LossFunction>(double a)>;

// The one registry of losses (adding one = one line). `a` is the scale in
// residual units.
const std::map<std::string, Factory>& Registry() {
  static const std::map<std::string, Factory> registry = {
      {"none", [](double) { return std::unique_ptr<ceres::LossFunction>(); }},
      {"huber", [](double a) { return std::make_unique<ceres::HuberLoss>(a); }},
      {"cauchy", [](double a) { return std::make_unique<ceres::CauchyLoss>(a); }},
      {"tukey", [](double a) { return std::make_unique<ceres::TukeyLoss>(a); }},
      {"softl1", [](double a) { return std::make_unique<ceres::SoftLOneLoss>(a); }},
      {"arctan", [](double a) { return std::make_unique<ceres::ArctanLoss>(a * a); }},
  };
  return registry;
}

std::string ValidNames() {
  std::string s;
  for (const auto& n : LossNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

std::vector<std::string> LossNames() {
  std::vector<std::string> names;
  for (const auto& kv : Registry()) names.push_back(kv.first);
  return names;
}

bool CheckLoss(const std::string& name, double scale, std::string* why) {
  if (Registry().count(name) == 0) {
    if (why) *why = "unknown loss '" + name + "' (valid: " + ValidNames() + ")";
    return false;
  }
  if (!(std::isfinite(scale) && scale > 0.0)) {
    if (why) *why = "loss scale must be finite and > 0, got " + std::to_string(scale);
    return false;
  }
  return true;
}

std::unique_ptr<ceres::LossFunction> CreateLoss(const std::string& name, double scale) {
  std::string why;
  if (!CheckLoss(name, scale, &why)) throw Error(why);
  return Registry().at(name)(scale);
}

}  // namespace evtrack
