#pragma once
// TrackerConfig: one tracker variant, one YAML file (configs/trackers/X.yaml):
//
//   name: tsem4000
//   policy:          {name: ts|em|tsem, lambda_mode: esvo|canonical, lambda_threshold: 31}
//   representations: {ts: {...TimeSurface keys}, em: {...EventMap keys}}
//   tracker:         {...TrackerOptions keys (solvers/tracker.h)}
//   degeneracy:      {esvo_batch_size: 300}
//   estimator:       {name: per_frame, ...its keys}   (solvers/vo/estimator.h)
//   pipeline:        {tracking_rate_hz: 100, map: auto|gt|stereo|..., reinit: auto|gt|map}
//   gt_map:          {...}  one block per registered map source (solvers/vo/map_source.h):
//                           gt -> gt_map (solvers/gt_map.h), stereo -> mapper
//
// A missing key takes its default; an unknown key, a wrong type or an
// out-of-range value throws Error "<file>: key '<block>.<name>': <why>". The
// representation blocks are validated when the odometry creates the
// representations (they need the sequence's rig); ValidateRepresentations()
// does it early against a given rig. Cross-field checks: tracker.min_valid_points
// <= tracker.max_points; em.trigger every_n needs a policy that may use the EM.
#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>
#include <string>

#include "core/camera.h"
#include "core/config.h"
#include "solvers/degeneracy.h"
#include "solvers/representation_policy.h"
#include "solvers/tracker.h"

namespace evtrack {

// How a lost track is recovered (pipeline.reinit, or `evtrack track --reinit`):
//   gt   restart from the ground-truth pose at the next map refresh
//        (tracking-only studies with --map gt);
//   map  hold the last pose and track on against the next map: the run never
//        looks at ground truth after the first pose (visual odometry).
enum class ReinitMode { kGroundTruth, kMap };
const char* ReinitModeName(ReinitMode m);  // "gt" | "map"

struct PipelineOptions {
  double tracking_rate_hz = 100.0;  // ticks on this grid unless em.trigger is every_n
  std::string map = "auto";         // map source; auto: gt if the input has ground-truth depth, else stereo
  std::string reinit = "auto";      // gt | map | auto (gt with --map gt, map with any other source)

  template <class Self, class V>
  static void Fields(Self& s, V&& v) {
    v("tracking_rate_hz", s.tracking_rate_hz);
    v("map", s.map);
    v("reinit", s.reinit);
  }
  void Read(YamlReader& r) { ReadFields(r, this); }
  bool Check(std::string* why) const;
  YAML::Node ToYaml() const { return FieldsToYaml(*this); }

  // The map source for a sequence (`map`, or auto's choice).
  std::string ResolveMap(bool sequence_has_depth) const;
  // The reinit mode for a map source (auto: gt for a source built from
  // ground truth, map otherwise); false (*why) for reinit gt with a source
  // that is not built from ground truth.
  bool ResolveReinit(const std::string& map_source, bool source_uses_ground_truth, ReinitMode* mode,
                     std::string* why) const;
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
  std::string estimator_name = "per_frame";
  YAML::Node estimator_node;  // the estimator block as given (with name)
  // Map-source blocks as given, by block key ("gt_map", "mapper", ...).
  std::map<std::string, YAML::Node> map_source_nodes;

  static TrackerConfig FromFile(const std::string& path);
  static TrackerConfig FromString(const std::string& text, const std::string& name = "<string>");

  // Fresh policy instance (policies may keep state).
  std::unique_ptr<RepresentationPolicy> CreatePolicy() const;
  // Reader over a representation block (for CreateRepresentation), keys named
  // "representations.ts.*" in errors.
  YamlReader RepresentationReader(const std::string& which) const;
  // Reader over the estimator block (without `name`) and over a map source's block.
  YamlReader EstimatorReader() const;
  YamlReader MapSourceReader(const std::string& source_name) const;
  // Creates both representations once to validate their blocks; throws Error.
  void ValidateRepresentations(const StereoRig& rig) const;
  // Effective configuration: defaults filled for every block but the
  // representations (as given here; Odometry::EffectiveConfig fills them).
  YAML::Node ToYaml() const;
  // ToYaml() with the representation blocks filled too (each created once on
  // `rig`; their options do not depend on it): every key with its value, in a
  // fixed order. Throws Error naming the key for a bad block.
  YAML::Node EffectiveYaml(const StereoRig& rig) const;
};

}  // namespace evtrack
