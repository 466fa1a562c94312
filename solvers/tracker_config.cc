#include "solvers/tracker_config.h"

#include "representations/representation.h"

namespace evtrack {

void PipelineOptions::Read(YamlReader& r) {
  r.Get("tracking_rate_hz", &tracking_rate_hz);
  r.Finish();
}

bool PipelineOptions::Check(std::string* why) const {
  if (!(tracking_rate_hz > 0.0 && tracking_rate_hz <= 10000.0)) {
    *why = "key 'pipeline.tracking_rate_hz' must be in (0, 10000], got " + std::to_string(tracking_rate_hz);
    return false;
  }
  return true;
}

namespace {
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
    YamlReader g = r.Child("gt_map");
    c.gt_map.Read(g);
    CheckOrThrow(c.gt_map, c.file);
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
  YamlReader p(policy_node.IsDefined() && !policy_node.IsNull() ? YAML::Clone(policy_node)
                                                                : YAML::Node(YAML::NodeType::Map),
               file, "policy");
  return ::evtrack::CreatePolicy(policy_name, &p);
}

YamlReader TrackerConfig::RepresentationReader(const std::string& which) const {
  const YAML::Node& n = which == "em" ? em_node : ts_node;
  return YamlReader(n.IsDefined() && n.IsMap() ? YAML::Clone(n) : YAML::Node(YAML::NodeType::Map), file,
                    "representations." + which);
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
  reps["ts"] =
      ts_node.IsDefined() && ts_node.IsMap() ? YAML::Clone(ts_node) : YAML::Node(YAML::NodeType::Map);
  reps["em"] =
      em_node.IsDefined() && em_node.IsMap() ? YAML::Clone(em_node) : YAML::Node(YAML::NodeType::Map);
  n["representations"] = reps;
  n["tracker"] = tracker.ToYaml();
  YAML::Node d;
  d["esvo_batch_size"] = degeneracy.esvo_batch_size;
  n["degeneracy"] = d;
  YAML::Node p;
  p["tracking_rate_hz"] = pipeline.tracking_rate_hz;
  n["pipeline"] = p;
  n["gt_map"] = gt_map.ToYaml();
  return n;
}

}  // namespace evtrack
