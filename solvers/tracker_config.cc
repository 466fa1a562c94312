#include "solvers/tracker_config.h"

#include "representations/representation.h"
#include "solvers/vo/estimator.h"
#include "solvers/vo/map_source.h"

namespace evtrack {

const char* ReinitModeName(ReinitMode m) { return m == ReinitMode::kGroundTruth ? "gt" : "map"; }

bool PipelineOptions::Check(std::string* why) const {
  if (!(tracking_rate_hz > 0.0 && tracking_rate_hz <= 10000.0)) {
    *why = KeyError("pipeline.tracking_rate_hz",
                    "must be in (0, 10000], got " + std::to_string(tracking_rate_hz));
    return false;
  }
  if (map != "auto" && !FindMapSource(map)) {
    std::string known;
    for (const std::string& n : MapSourceNames()) known += "|" + n;
    *why = KeyError("pipeline.map", "unknown map source '" + map + "' (known: auto" + known + ")");
    return false;
  }
  if (reinit != "auto" && reinit != "gt" && reinit != "map") {
    *why = KeyError("pipeline.reinit", "must be auto, gt or map, got '" + reinit + "'");
    return false;
  }
  return true;
}

std::string PipelineOptions::ResolveMap(bool sequence_has_depth) const {
  if (map != "auto") return map;
  return sequence_has_depth ? "gt" : "stereo";
}

bool PipelineOptions::ResolveReinit(const std::string& map_source, bool source_uses_ground_truth,
                                    ReinitMode* mode, std::string* why) const {
  if (reinit == "auto") {
    *mode = source_uses_ground_truth ? ReinitMode::kGroundTruth : ReinitMode::kMap;
    return true;
  }
  if (reinit == "gt" && !source_uses_ground_truth) {
    *why = "reinit gt (restart from ground truth) is for tracking-only runs with --map gt; with --map " +
           map_source + " use --reinit map";
    return false;
  }
  *mode = reinit == "gt" ? ReinitMode::kGroundTruth : ReinitMode::kMap;
  return true;
}

namespace {

YAML::Node MapOrEmpty(const YAML::Node& n) {
  return n.IsDefined() && n.IsMap() ? YAML::Clone(n) : YAML::Node(YAML::NodeType::Map);
}

TrackerConfig Parse(YamlReader r) {
  TrackerConfig c;
  c.file = r.file();
  r.Get("name", &c.name);
  {
    YamlReader p = r.Child("policy");
    p.Get("name", &c.policy_name);
    c.policy_node = YAML::Clone(p.node());
    // Validate now (unknown keys, bad values); instances are created per run.
    ::evtrack::CreatePolicy(c.policy_name, &p);
  }
  {
    YamlReader reps = r.Child("representations");
    YamlReader ts = reps.Child("ts");
    YamlReader em = reps.Child("em");
    c.ts_node = YAML::Clone(ts.node());
    c.em_node = YAML::Clone(em.node());
    reps.Finish();
  }
  {
    YamlReader t = r.Child("tracker");
    c.tracker.Read(t);
  }
  {
    YamlReader d = r.Child("degeneracy");
    c.degeneracy.Read(d);
    CheckOrThrow(c.degeneracy, c.file);
  }
  {
    YamlReader p = r.Child("pipeline");
    c.pipeline.Read(p);
    CheckOrThrow(c.pipeline, c.file);
  }
  {
    YamlReader e = r.Child("estimator");
    e.Get("name", &c.estimator_name);
    c.estimator_node = YAML::Clone(e.node());
    CreateEstimator(c.estimator_name, &e, c.tracker);  // validates the block
  }
  for (const std::string& source : MapSourceNames()) {
    const MapSourceRegistration* reg = FindMapSource(source);
    if (!r.Has(reg->config_block)) continue;
    YamlReader b = r.Child(reg->config_block);
    c.map_source_nodes[reg->config_block] = YAML::Clone(b.node());
    reg->effective_options(&b);  // validates the block
  }
  r.Finish();
  return c;
}

}  // namespace

TrackerConfig TrackerConfig::FromFile(const std::string& path) { return Parse(YamlReader::FromFile(path)); }

TrackerConfig TrackerConfig::FromString(const std::string& text, const std::string& name) {
  return Parse(YamlReader::FromString(text, name));
}

std::unique_ptr<RepresentationPolicy> TrackerConfig::CreatePolicy() const {
  YamlReader p(MapOrEmpty(policy_node), file, "policy");
  return ::evtrack::CreatePolicy(policy_name, &p);
}

YamlReader TrackerConfig::RepresentationReader(const std::string& which) const {
  return YamlReader(MapOrEmpty(which == "em" ? em_node : ts_node), file, "representations." + which);
}

YamlReader TrackerConfig::EstimatorReader() const {
  YamlReader e(MapOrEmpty(estimator_node), file, "estimator");
  e.Ignore("name");
  return e;
}

YamlReader TrackerConfig::MapSourceReader(const std::string& source_name) const {
  const MapSourceRegistration* reg = FindMapSource(source_name);
  const std::string block = reg ? reg->config_block : source_name;
  const auto it = map_source_nodes.find(block);
  return YamlReader(it == map_source_nodes.end() ? YAML::Node(YAML::NodeType::Map) : MapOrEmpty(it->second),
                    file, block);
}

void TrackerConfig::ValidateRepresentations(const StereoRig& rig) const {
  for (const char* w : {"ts", "em"}) {
    YamlReader r = RepresentationReader(w);
    CreateRepresentation(w, &r, rig, CameraSide::kLeft);
  }
}

YAML::Node TrackerConfig::ToYaml() const {
  YAML::Node n;
  n["name"] = name;
  n["policy"] = CreatePolicy()->ToYaml();
  YAML::Node reps;
  reps["ts"] = MapOrEmpty(ts_node);
  reps["em"] = MapOrEmpty(em_node);
  n["representations"] = reps;
  n["tracker"] = tracker.ToYaml();
  n["degeneracy"] = degeneracy.ToYaml();
  {
    YamlReader e = EstimatorReader();
    n["estimator"] = CreateEstimator(estimator_name, &e, tracker)->ToYaml();
  }
  n["pipeline"] = pipeline.ToYaml();
  for (const std::string& source : MapSourceNames()) {
    const MapSourceRegistration* reg = FindMapSource(source);
    YamlReader b = MapSourceReader(source);
    n[reg->config_block] = reg->effective_options(&b);
  }
  return n;
}

YAML::Node TrackerConfig::EffectiveYaml(const StereoRig& rig) const {
  YAML::Node n = ToYaml();
  for (const char* which : {"ts", "em"}) {
    YamlReader r = RepresentationReader(which);
    n["representations"][which] = CreateRepresentation(which, &r, rig, CameraSide::kLeft)->OptionsYaml();
  }
  return n;
}

}  // namespace evtrack
