#pragma once
// RepresentationPolicy: decides, per frame, whether the tracker aligns the
// map onto the time surface (TS) or onto the event map (EM).
//
// A policy sees the frame's context (FrameContext): the degeneracy lambdas
// of the TS problem at the initial pose in both modes (solvers/degeneracy.h),
// event counts and its previous decision. Policies are created by name from
// YAML; built-ins:
//   ts    always TS
//   em    always EM (N events: the EM representation's own option)
//   tsem  TS unless lambda < lambda_threshold, then EM (the seed's TSEM;
//         lambda in `lambda_mode`, esvo by default so 31 means what the
//         paper meant). Decided afresh every frame, no hysteresis.
// YAML options (block `policy:` of a tracker config): name, lambda_mode
// (esvo|canonical|esvo_literal), resample_on_switch (false), lambda_threshold
// (tsem only).
//
// Adding a policy (hysteresis, event rate, ...): one class deriving from
// RepresentationPolicy and one line in RegisterBuiltinPolicies()
// (representation_policy.cc), or a RegisterPolicy() call before use.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "solvers/degeneracy.h"

namespace evtrack {

enum class RepresentationKind { kTs, kEm };
const char* RepresentationKindName(RepresentationKind k);  // "ts" | "em"

struct FrameContext {
  int64_t t_ns = 0;
  int frame_index = 0;
  double lambda_canonical = 0.0;
  double lambda_esvo = 0.0;
  double lambda_esvo_literal_min = 0.0;  // lambda_mode esvo_literal only (solvers/degeneracy.h)
  uint64_t events_total = 0;             // left events seen so far
  uint64_t events_since_last_frame = 0;  // left events since the previous frame
  bool has_previous = false;
  RepresentationKind previous = RepresentationKind::kTs;
  double Lambda(LambdaMode m) const {
    return m == LambdaMode::kEsvo
               ? lambda_esvo
               : (m == LambdaMode::kEsvoLiteral ? lambda_esvo_literal_min : lambda_canonical);
  }
};

class RepresentationPolicy {
 public:
  virtual ~RepresentationPolicy() = default;
  virtual std::string name() const = 0;
  // May keep state (e.g. hysteresis); called once per frame in time order.
  virtual RepresentationKind Decide(const FrameContext& context) = 0;
  // Whether Decide can ever return kind k (the pipeline skips feeding an EM
  // builder a policy never asks for).
  virtual bool MayUse(RepresentationKind k) const = 0;
  // Mode in which `lambda` of the FrameRecord is reported.
  LambdaMode lambda_mode() const { return lambda_mode_; }
  void set_lambda_mode(LambdaMode m) { lambda_mode_ = m; }
  // The threshold a degenerate frame is judged by (tsem), -infinity for
  // policies without one: the esvo_literal lambda reported in frames.csv is
  // the original's max of batch minima up to the first batch below it.
  virtual double lambda_threshold_or_none() const { return -std::numeric_limits<double>::infinity(); }
  // policy.resample_on_switch: on a frame tracked on the EM, draw a new point
  // sample on the EM (the original's TSEM calls resetRegProblem again)
  // instead of reusing the TS sample (evtrack's default).
  bool resample_on_switch() const { return resample_on_switch_; }
  void set_resample_on_switch(bool b) { resample_on_switch_ = b; }
  // The policy's options as YAML (effective configuration).
  virtual YAML::Node ToYaml() const;

 private:
  LambdaMode lambda_mode_ = LambdaMode::kEsvo;
  bool resample_on_switch_ = false;
};

// Reads the remaining keys of `options` (name and lambda_mode are read by
// CreatePolicy) and must call options->Finish().
using PolicyFactory = std::function<std::unique_ptr<RepresentationPolicy>(YamlReader* options)>;

void RegisterPolicy(const std::string& name, PolicyFactory factory);
std::vector<std::string> RegisteredPolicies();

// Creates the policy `name`; `options` (may be null) holds its YAML block.
// Throws Error naming the file and key for an unknown name or a bad option.
std::unique_ptr<RepresentationPolicy> CreatePolicy(const std::string& name, YamlReader* options);

// Built-in classes (exposed for tests and for composition).
class TsOnlyPolicy : public RepresentationPolicy {
 public:
  std::string name() const override { return "ts"; }
  RepresentationKind Decide(const FrameContext&) override { return RepresentationKind::kTs; }
  bool MayUse(RepresentationKind k) const override { return k == RepresentationKind::kTs; }
};

class EmOnlyPolicy : public RepresentationPolicy {
 public:
  std::string name() const override { return "em"; }
  RepresentationKind Decide(const FrameContext&) override { return RepresentationKind::kEm; }
  bool MayUse(RepresentationKind k) const override { return k == RepresentationKind::kEm; }
};

class TsEmThresholdPolicy : public RepresentationPolicy {
 public:
  explicit TsEmThresholdPolicy(double lambda_threshold = 31.0) : lambda_threshold_(lambda_threshold) {}
  std::string name() const override { return "tsem"; }
  RepresentationKind Decide(const FrameContext& c) override {
    return c.Lambda(lambda_mode()) < lambda_threshold_ ? RepresentationKind::kEm : RepresentationKind::kTs;
  }
  bool MayUse(RepresentationKind) const override { return true; }
  double lambda_threshold() const { return lambda_threshold_; }
  double lambda_threshold_or_none() const override { return lambda_threshold_; }
  YAML::Node ToYaml() const override;

 private:
  double lambda_threshold_;
};

}  // namespace evtrack
