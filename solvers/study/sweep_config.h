#pragma once
// A sweep: the matrix variants x sequences x trials (x lambda_th values) of
// `evtrack track` runs, read from one YAML file (configs/sweeps/X.yaml):
//
//   name: paper
//   trials: 10                  # trial k runs the tracker with --seed seed + k
//   seed: 1
//   vary_sequence_seed: false   # true: trial k also passes --sequence-seed sequence_seed + k
//   sequence_seed: 1
//   duration_s: 10              # built-in sequences: length (-1: their default); --duration
//   start_s: -1                 # optional --start / --end (seconds from the sequence start)
//   end_s: -1
//   dataset: ""                 # optional --dataset for real recordings
//   sequences:                  # built-in names, paths, or maps
//     - simu_office_planar
//     - {name: box, input: /data/boxes_6dof.bag, groundtruth: /data/box_gt.txt}
//   variants:                   # name = table column; config relative to the sweep file,
//     - {name: TS, config: ../trackers/ts.yaml}          # the working directory or the source tree
//     - {name: TS-huber10, config: ../trackers/ts.yaml, overrides: {tracker.loss.scale: 10}}
//   lambda_th: [10, 31, 100]    # optional axis, applied to lambda_variants (default: all)
//   lambda_key: policy.lambda_threshold
//   lambda_variants: [TSEM4000]
//   snapshot_at_s: [2.0]        # passed as --snapshot-at to trial 0 of every variant
//   failed_lost_fraction: 0.1   # a trial losing more than this fraction of frames is failed
//   eval: {align: se3, assoc: unique, max_dt_s: 0.02, rpe_delta_s: 1.0,
//          fit_time_offset: true, time_offset_range_s: 0.1, time_offset_resolution_s: 1.0e-4}
//                               # the fitted lag of every run (core/eval/time_offset.h): table_ate.md
//
// Overrides are dotted key paths into the variant's tracker YAML with any
// YAML value; the run's effective config (base + overrides + lambda) is
// written into its run folder and passed with --config. So a new comparison
// is a new sweep file, not code. Errors name the sweep file and the key.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/eval/trajectory_error.h"

namespace evtrack {

struct SweepSequence {
  std::string name;         // row label
  std::string input;        // built-in name or path, passed as --sequence
  std::string groundtruth;  // optional TUM file; empty: the sequence's own ground truth
};

struct SweepVariant {
  std::string name;         // column label
  std::string config_path;  // resolved tracker YAML
  YAML::Node overrides;     // map: dotted key -> value (may be null)
};

struct SweepConfig {
  std::string file;  // the sweep YAML it came from
  std::string name = "sweep";
  int trials = 10;
  int64_t seed = 1;
  bool vary_sequence_seed = false;
  int64_t sequence_seed = 1;
  double duration_s = -1;
  double start_s = -1, end_s = -1;
  std::string dataset;
  std::vector<SweepSequence> sequences;
  std::vector<SweepVariant> variants;
  std::vector<double> lambda_th;
  std::string lambda_key = "policy.lambda_threshold";
  std::vector<std::string> lambda_variants;  // empty: every variant
  std::vector<double> snapshot_at_s;
  double failed_lost_fraction = 0.1;
  TrajectoryEvalOptions eval = DefaultSweepEval();
  // The sweep's evaluation defaults: the library's, with the lag fitted.
  static TrajectoryEvalOptions DefaultSweepEval() {
    TrajectoryEvalOptions o;
    o.fit_time_offset = true;
    return o;
  }
  // Optional (set by `evtrack sweep` for its own tracker, not read from the
  // YAML): the canonical text of a variant's effective tracker config (every
  // default filled in, keys in a fixed order; throws Error naming the key of
  // a bad config). When set, each job's config.yaml and key are made from it,
  // so a sweep resumes its finished runs across changes of form only (key
  // order, comments, a default written out or left implicit) and reruns
  // them when a value that matters changed. Empty: the YAML text as merged.
  std::function<std::string(const std::string& yaml_text, const std::string& where)> canonicalize_config;

  // Reads and validates; relative config paths are tried against the
  // sweep file's folder, the working directory, then each of search_roots.
  // Throws Error naming the file and the key.
  static SweepConfig FromFile(const std::string& path, const std::vector<std::string>& search_roots = {});
  static SweepConfig FromString(const std::string& text, const std::string& name,
                                const std::vector<std::string>& search_roots = {});
  bool Check(std::string* why) const;
  bool LambdaAppliesTo(const std::string& variant) const;
};

// One run of the matrix.
struct SweepJob {
  size_t index = 0;
  std::string sequence;  // SweepSequence::name
  std::string variant;   // SweepVariant::name
  std::string column;    // variant, or "variant@lambda=31" on the lambda axis
  bool has_lambda = false;
  double lambda_th = 0;
  int trial = 0;
  int64_t seed = 0;
  int64_t sequence_seed = -1;    // -1: not passed
  bool snapshots = false;        // trial 0 passes --snapshot-at
  std::string rel_dir;           // "runs/<sequence>/<column>/trial_<k>"
  std::string effective_config;  // YAML text written as config.yaml
  std::string key;               // hash of everything that determines the run's output
};

// Deterministic order: sequences, then variants, then lambda values, then
// trials. Throws Error when an override cannot be applied (names the key).
std::vector<SweepJob> ExpandJobs(const SweepConfig& config);

// Sets a dotted key path in a YAML map, creating intermediate maps; throws
// Error (naming `where` and the key) if an intermediate node is not a map.
void SetYamlPath(YAML::Node root, const std::string& dotted_key, const YAML::Node& value,
                 const std::string& where);
// Value at a dotted path, or an undefined/null node.
YAML::Node GetYamlPath(const YAML::Node& root, const std::string& dotted_key);

// Folder-safe label: [A-Za-z0-9._=@-], anything else becomes '_'.
std::string SafeLabel(const std::string& s);
// "31", "158", "0.5": shortest round-trip formatting for labels.
std::string FormatNumberLabel(double v);

}  // namespace evtrack
