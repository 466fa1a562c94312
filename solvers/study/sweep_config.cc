#include "solvers/study/sweep_config.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "core/config.h"
#include "core/status.h"

namespace evtrack {

namespace fs = std::filesystem;

namespace {

std::string ResolvePath(const std::string& p, const std::string& sweep_file,
                        const std::vector<std::string>& roots) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  std::vector<fs::path> candidates;
  if (!sweep_file.empty() && sweep_file[0] != '<')
    candidates.push_back(fs::path(sweep_file).parent_path() / p);
  candidates.push_back(fs::current_path() / p);
  for (const std::string& r : roots) candidates.push_back(fs::path(r) / p);
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::exists(c, ec)) return fs::weakly_canonical(c, ec).string();
  }
  return p;  // reported as missing by Check()
}

uint64_t Fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

SweepConfig Parse(YamlReader r, const std::vector<std::string>& roots) {
  SweepConfig c;
  c.file = r.file();
  r.Get("name", &c.name);
  r.Get("trials", &c.trials);
  r.Get("seed", &c.seed);
  r.Get("vary_sequence_seed", &c.vary_sequence_seed);
  r.Get("sequence_seed", &c.sequence_seed);
  r.Get("duration_s", &c.duration_s);
  r.Get("start_s", &c.start_s);
  r.Get("end_s", &c.end_s);
  r.Get("dataset", &c.dataset);
  if (!c.dataset.empty()) c.dataset = ResolvePath(c.dataset, c.file, roots);
  r.Get("lambda_th", &c.lambda_th);
  r.Get("lambda_key", &c.lambda_key);
  r.Get("lambda_variants", &c.lambda_variants);
  r.Get("snapshot_at_s", &c.snapshot_at_s);
  r.Get("failed_lost_fraction", &c.failed_lost_fraction);

  r.Ignore("sequences");
  const YAML::Node seqs = r.node()["sequences"];
  if (!seqs.IsDefined() || !seqs.IsSequence() || seqs.size() == 0)
    r.Fail("sequences",
           "must be a non-empty list of sequence names, paths or {name, input, groundtruth} maps");
  for (size_t i = 0; i < seqs.size(); ++i) {
    const std::string key = "sequences[" + std::to_string(i) + "]";
    SweepSequence s;
    if (seqs[i].IsScalar()) {
      s.input = seqs[i].Scalar();
      s.name = fs::path(s.input).filename().string();
      if (s.name.empty()) s.name = s.input;
      // A path that exists relative to the sweep file is resolved; names stay names.
      const std::string resolved = ResolvePath(s.input, c.file, {});
      if (resolved != s.input) s.input = resolved;
    } else if (seqs[i].IsMap()) {
      YamlReader m(seqs[i], c.file, key);
      m.GetRequired("input", &s.input);
      s.name = fs::path(s.input).filename().string();
      m.Get("name", &s.name);
      m.Get("groundtruth", &s.groundtruth);
      m.Finish();
      s.input = ResolvePath(s.input, c.file, {});
      if (!s.groundtruth.empty()) s.groundtruth = ResolvePath(s.groundtruth, c.file, roots);
    } else {
      r.Fail(key, "expected a sequence name/path or a map");
    }
    c.sequences.push_back(s);
  }

  r.Ignore("variants");
  const YAML::Node vars = r.node()["variants"];
  if (!vars.IsDefined() || !vars.IsSequence() || vars.size() == 0)
    r.Fail("variants", "must be a non-empty list of {name, config, overrides} maps");
  for (size_t i = 0; i < vars.size(); ++i) {
    const std::string key = "variants[" + std::to_string(i) + "]";
    if (!vars[i].IsMap()) r.Fail(key, "expected a map {name, config, overrides}");
    YamlReader m(vars[i], c.file, key);
    SweepVariant v;
    m.GetRequired("name", &v.name);
    m.GetRequired("config", &v.config_path);
    m.Ignore("overrides");
    const YAML::Node ov = vars[i]["overrides"];
    if (ov.IsDefined() && !ov.IsNull()) {
      if (!ov.IsMap()) m.Fail("overrides", "expected a map of dotted keys to values");
      v.overrides = YAML::Clone(ov);
    }
    m.Finish();
    const std::string resolved = ResolvePath(v.config_path, c.file, roots);
    std::error_code ec;
    if (!fs::exists(resolved, ec)) m.Fail("config", "file '" + v.config_path + "' not found");
    v.config_path = resolved;
    c.variants.push_back(v);
  }

  {
    YamlReader e = r.Child("eval");
    std::string align = AlignmentMethodName(c.eval.align), assoc = AssociationRuleName(c.eval.assoc);
    e.Get("align", &align);
    e.Get("assoc", &assoc);
    if (!ParseAlignmentMethod(align, &c.eval.align)) e.Fail("align", "must be se3, sim3, posyaw or none");
    if (!ParseAssociationRule(assoc, &c.eval.assoc)) e.Fail("assoc", "must be unique or nearest");
    e.Get("max_dt_s", &c.eval.max_dt_s);
    e.Get("rpe_delta_s", &c.eval.rpe_delta_s);
    e.Get("rpe_delta_m", &c.eval.rpe_delta_m);
    e.Get("fit_time_offset", &c.eval.fit_time_offset);
    e.Get("time_offset_range_s", &c.eval.time_offset.range_s);
    e.Get("time_offset_resolution_s", &c.eval.time_offset.resolution_s);
    std::string why;
    if (c.eval.fit_time_offset && !c.eval.time_offset.Check(&why))
      e.Fail(why.rfind("time-offset-resolution", 0) == 0 ? "time_offset_resolution_s" : "time_offset_range_s",
             why);
    e.Finish();
  }
  r.Finish();
  CheckOrThrow(c, c.file);
  return c;
}

}  // namespace

SweepConfig SweepConfig::FromFile(const std::string& path, const std::vector<std::string>& search_roots) {
  std::error_code ec;
  std::string abs = fs::exists(path, ec) ? fs::weakly_canonical(path, ec).string() : path;
  YamlReader r = YamlReader::FromFile(path);
  return Parse(YamlReader(r.node(), abs), search_roots);
}

SweepConfig SweepConfig::FromString(const std::string& text, const std::string& name,
                                    const std::vector<std::string>& search_roots) {
  return Parse(YamlReader::FromString(text, name), search_roots);
}

bool SweepConfig::Check(std::string* why) const {
  if (trials < 1) {
    *why = "key 'trials' must be >= 1, got " + std::to_string(trials);
    return false;
  }
  if (seed < 0) {
    *why = "key 'seed' must be >= 0";
    return false;
  }
  if (!(failed_lost_fraction >= 0 && failed_lost_fraction <= 1)) {
    *why = "key 'failed_lost_fraction' must be in [0, 1]";
    return false;
  }
  std::set<std::string> names;
  for (const SweepSequence& s : sequences)
    if (!names.insert(SafeLabel(s.name)).second) {
      *why = "key 'sequences': two sequences are named '" + s.name + "' (give them distinct name:)";
      return false;
    }
  names.clear();
  for (const SweepVariant& v : variants)
    if (!names.insert(SafeLabel(v.name)).second) {
      *why = "key 'variants': two variants are named '" + v.name + "'";
      return false;
    }
  for (const std::string& v : lambda_variants)
    if (!names.count(SafeLabel(v))) {
      *why = "key 'lambda_variants': no variant named '" + v + "'";
      return false;
    }
  for (double l : lambda_th)
    if (!std::isfinite(l)) {
      *why = "key 'lambda_th': values must be finite";
      return false;
    }
  if (!lambda_th.empty() && lambda_key.empty()) {
    *why = "key 'lambda_key' must name the tracker option that lambda_th sets";
    return false;
  }
  std::string w;
  if (!eval.Check(&w)) {
    *why = "key 'eval': " + w;
    return false;
  }
  return true;
}

bool SweepConfig::LambdaAppliesTo(const std::string& variant) const {
  if (lambda_th.empty()) return false;
  if (lambda_variants.empty()) return true;
  for (const std::string& v : lambda_variants)
    if (v == variant) return true;
  return false;
}

void SetYamlPath(YAML::Node root, const std::string& dotted_key, const YAML::Node& value,
                 const std::string& where) {
  std::vector<std::string> parts;
  std::stringstream ss(dotted_key);
  std::string p;
  while (std::getline(ss, p, '.')) {
    if (p.empty()) throw Error(where + ": override key '" + dotted_key + "' has an empty component");
    parts.push_back(p);
  }
  if (parts.empty()) throw Error(where + ": empty override key");
  YAML::Node node = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node child = node[parts[i]];
    if (!child.IsDefined() || child.IsNull()) {
      node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child = node[parts[i]];
    } else if (!child.IsMap()) {
      throw Error(where + ": override key '" + dotted_key + "': '" + parts[i] +
                  "' is not a map in the tracker config");
    }
    node.reset(child);
  }
  node[parts.back()] = YAML::Clone(value);
}

YAML::Node GetYamlPath(const YAML::Node& root, const std::string& dotted_key) {
  YAML::Node node = YAML::Clone(root);
  std::stringstream ss(dotted_key);
  std::string p;
  while (std::getline(ss, p, '.')) {
    if (!node.IsMap()) return YAML::Node();
    YAML::Node child = node[p];
    if (!child.IsDefined()) return YAML::Node();
    node.reset(child);
  }
  return node;
}

std::string SafeLabel(const std::string& s) {
  std::string out = s;
  for (char& ch : out) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                    ch == '.' || ch == '_' || ch == '-' || ch == '=' || ch == '@';
    if (!ok) ch = '_';
  }
  if (out.empty() || out == "." || out == "..") out = "_" + out;
  return out;
}

std::string FormatNumberLabel(double v) {
  // Shortest "%g" text that reads back as v, preferring no exponent.
  char buf[64];
  for (int allow_exp = 0; allow_exp < 2; ++allow_exp)
    for (int prec = 1; prec <= 17; ++prec) {
      std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
      if (std::strtod(buf, nullptr) == v && (allow_exp || !std::strchr(buf, 'e'))) return buf;
    }
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::vector<SweepJob> ExpandJobs(const SweepConfig& c) {
  std::vector<SweepJob> jobs;
  std::map<std::string, std::string> canonical;  // merged text -> canonical text
  for (const SweepSequence& s : c.sequences) {
    for (const SweepVariant& v : c.variants) {
      YAML::Node base;
      try {
        base = YAML::LoadFile(v.config_path);
      } catch (const YAML::Exception& e) {
        throw Error(v.config_path + ": malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " +
                    e.msg);
      }
      if (base.IsNull()) base = YAML::Node(YAML::NodeType::Map);
      if (!base.IsMap()) throw Error(v.config_path + ": expected a YAML map at the top level");
      if (v.overrides.IsDefined() && v.overrides.IsMap())
        for (const auto& kv : v.overrides)
          SetYamlPath(base, kv.first.as<std::string>(), kv.second, c.file + ": variant '" + v.name + "'");
      std::vector<std::pair<bool, double>> lambdas;
      if (c.LambdaAppliesTo(v.name)) {
        for (double l : c.lambda_th) lambdas.push_back({true, l});
      } else {
        lambdas.push_back({false, 0.0});
      }
      for (const auto& [has_lambda, lambda] : lambdas) {
        YAML::Node cfg = YAML::Clone(base);
        if (has_lambda) SetYamlPath(cfg, c.lambda_key, YAML::Node(lambda), c.file + ": key 'lambda_key'");
        const std::string column = has_lambda ? v.name + "@lambda=" + FormatNumberLabel(lambda) : v.name;
        std::string text = ToYamlString(cfg) + "\n";
        if (c.canonicalize_config) {
          auto it = canonical.find(text);
          if (it == canonical.end())
            it = canonical
                     .emplace(text, c.canonicalize_config(text, c.file + ": variant '" + column +
                                                                    "' (effective tracker config)"))
                     .first;
          text = it->second;
        }
        for (int k = 0; k < c.trials; ++k) {
          SweepJob j;
          j.index = jobs.size();
          j.sequence = s.name;
          j.variant = v.name;
          j.column = column;
          j.has_lambda = has_lambda;
          j.lambda_th = lambda;
          j.trial = k;
          j.seed = c.seed + k;
          j.sequence_seed = c.vary_sequence_seed ? c.sequence_seed + k : -1;
          j.snapshots = k == 0 && !c.snapshot_at_s.empty();
          j.rel_dir = "runs/" + SafeLabel(s.name) + "/" + SafeLabel(column) + "/trial_" + std::to_string(k);
          j.effective_config = text;
          std::ostringstream id;
          id << text << '\n'
             << s.input << '\n'
             << s.groundtruth << '\n'
             << c.dataset << '\n'
             << j.seed << ' ' << j.sequence_seed << ' ' << FormatNumberLabel(c.duration_s) << ' '
             << FormatNumberLabel(c.start_s) << ' ' << FormatNumberLabel(c.end_s) << '\n';
          if (j.snapshots)
            for (double t : c.snapshot_at_s) id << FormatNumberLabel(t) << ',';
          id << '\n'
             << AlignmentMethodName(c.eval.align) << AssociationRuleName(c.eval.assoc) << c.eval.max_dt_s
             << ' ' << c.eval.rpe_delta_s << ' ' << c.eval.rpe_delta_m << ' ' << c.failed_lost_fraction;
          if (c.eval.fit_time_offset)
            id << " lag " << c.eval.time_offset.range_s << ' ' << c.eval.time_offset.resolution_s;
          char buf[32];
          std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(Fnv1a(id.str())));
          j.key = buf;
          jobs.push_back(std::move(j));
        }
      }
    }
  }
  return jobs;
}

}  // namespace evtrack
