#include "solvers/representation_policy.h"

#include <map>
#include <mutex>

namespace evtrack {

const char* RepresentationKindName(RepresentationKind k) {
  return k == RepresentationKind::kEm ? "em" : "ts";
}

YAML::Node RepresentationPolicy::ToYaml() const {
  YAML::Node n;
  n["name"] = name();
  n["lambda_mode"] = LambdaModeName(lambda_mode_);
  n["resample_on_switch"] = resample_on_switch_;
  return n;
}

YAML::Node TsEmThresholdPolicy::ToYaml() const {
  YAML::Node n = RepresentationPolicy::ToYaml();
  n["lambda_threshold"] = lambda_threshold_;
  return n;
}

namespace {

std::map<std::string, PolicyFactory>& Registry() {
  static std::map<std::string, PolicyFactory> r;
  return r;
}

// The one list of built-in policies.
void RegisterBuiltinPolicies() {
  RegisterPolicy("ts", [](YamlReader* o) -> std::unique_ptr<RepresentationPolicy> {
    if (o) o->Finish();
    return std::make_unique<TsOnlyPolicy>();
  });
  RegisterPolicy("em", [](YamlReader* o) -> std::unique_ptr<RepresentationPolicy> {
    if (o) o->Finish();
    return std::make_unique<EmOnlyPolicy>();
  });
  RegisterPolicy("tsem", [](YamlReader* o) -> std::unique_ptr<RepresentationPolicy> {
    double th = 31.0;
    if (o) {
      o->Get("lambda_threshold", &th);
      if (!(th >= 0.0)) o->Fail("lambda_threshold", "must be >= 0, got " + std::to_string(th));
      o->Finish();
    }
    return std::make_unique<TsEmThresholdPolicy>(th);
  });
}

void EnsureBuiltins() {
  static std::once_flag once;
  std::call_once(once, RegisterBuiltinPolicies);
}

}  // namespace

void RegisterPolicy(const std::string& name, PolicyFactory factory) { Registry()[name] = std::move(factory); }

std::vector<std::string> RegisteredPolicies() {
  EnsureBuiltins();
  std::vector<std::string> names;
  for (const auto& kv : Registry()) names.push_back(kv.first);
  return names;
}

std::unique_ptr<RepresentationPolicy> CreatePolicy(const std::string& name, YamlReader* options) {
  EnsureBuiltins();
  const auto it = Registry().find(name);
  if (it == Registry().end()) {
    std::string known;
    for (const auto& kv : Registry()) known += (known.empty() ? "" : "|") + kv.first;
    const std::string msg = "unknown policy '" + name + "' (known: " + known + ")";
    if (options) options->Fail("name", msg);
    throw Error(msg);
  }
  LambdaMode mode = LambdaMode::kEsvo;
  bool resample = false;
  if (options) {
    options->Get("resample_on_switch", &resample);
    options->Ignore("name");
    std::string mode_name = LambdaModeName(mode);
    options->Get("lambda_mode", &mode_name);
    if (!ParseLambdaMode(mode_name, &mode))
      options->Fail("lambda_mode", "must be esvo, canonical or esvo_literal, got '" + mode_name + "'");
  }
  std::unique_ptr<RepresentationPolicy> p = it->second(options);
  p->set_lambda_mode(mode);
  p->set_resample_on_switch(resample);
  return p;
}

}  // namespace evtrack
