#pragma once
// TrackerConfig: one tracker variant, one YAML file (configs/trackers/X.yaml):
//
//   name: tsem4000
//   policy:          {name: ts|em|tsem, lambda_mode: esvo|canonical, lambda_threshold: 31}
//   representations: {ts: {...TimeSurface keys}, em: {...EventMap keys}}
//   tracker:         {...TrackerOptions keys (solvers/tracker.h)}
//   degeneracy:      {esvo_batch_size: 300}
//   pipeline:        {tracking_rate_hz: 100}
//   gt_map:          {...GtMapOptions keys (solvers/gt_map.h)}
//
// A missing key takes its default; an unknown key, a wrong type or an
// out-of-range value throws Error naming the file and the key. The
// representation blocks are validated when the pipeline creates the
// representations (they need the sequence's rig); ValidateRepresentations()
// does it early against a given rig.
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "core/camera.h"
#include "core/config.h"
#include "solvers/degeneracy.h"
#include "solvers/gt_map.h"
#include "solvers/representation_policy.h"
#include "solvers/tracker.h"

namespace evtrack {

struct PipelineOptions {
  double tracking_rate_hz = 100.0;
  void Read(YamlReader& r);
  bool Check(std::string* why) const;
};

struct TrackerConfig {
  std::string file;  // where it was read from ("<string>" for FromString)
  std::string name;
  std::string policy_name = "ts";
  YAML::Node policy_node;       // the policy block as given
  YAML::Node ts_node, em_node;  // representation blocks as given (may be null)
  TrackerOptions tracker;
  DegeneracyOptions degeneracy;
  PipelineOptions pipeline;
  GtMapOptions gt_map;

  static TrackerConfig FromFile(const std::string& path);
  static TrackerConfig FromString(const std::string& text, const std::string& name = "<string>");

  // Fresh policy instance (policies may keep state).
  std::unique_ptr<RepresentationPolicy> CreatePolicy() const;
  // Reader over a representation block (for CreateRepresentation), keys named
  // "representations.ts.*" in errors.
  YamlReader RepresentationReader(const std::string& which) const;
  // Creates both representations once to validate their blocks; throws Error.
  void ValidateRepresentations(const StereoRig& rig) const;
  // Effective configuration (defaults filled for tracker/policy/etc.; the
  // representation blocks as given).
  YAML::Node ToYaml() const;
};

}  // namespace evtrack
