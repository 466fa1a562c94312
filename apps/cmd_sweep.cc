// evtrack sweep --config configs/sweeps/X.yaml --out DIR [--jobs N]: runs a
// matrix of `evtrack track` processes, judges them, writes tables and plots.
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "core/io/tum.h"
#include "core/sim/simulator.h"
#include "solvers/study/plots.h"
#include "solvers/study/process.h"
#include "solvers/study/sweep_runner.h"
#include "solvers/study/tables.h"
#include "solvers/tracker_config.h"

DEFINE_int32(jobs, 1, "runs in parallel (separate processes)");
DEFINE_bool(emit_jobs, false,
            "do not run: write DIR/jobs.txt (GNU parallel: parallel -j N < DIR/jobs.txt) and DIR/slurm.sh "
            "(sbatch array), then build the tables with --collect");
DEFINE_bool(collect, false, "do not run: build tables and plots from the finished runs in DIR");
DEFINE_int32(job, -1, "run only job number N of the matrix (what jobs.txt / slurm.sh call)");
DEFINE_int32(trials, -1, "override the sweep's number of trials (-1: as in the file)");
DEFINE_bool(plots, true, "draw the plots (matplotlib via /usr/bin/python3); --noplots skips them");
DEFINE_string(tracker, "",
              "tracker command prefix, space separated (default: this evtrack binary + ' track'); the sweep "
              "appends the track flags");

namespace evtrack {
namespace app {
namespace {

namespace fs = std::filesystem;

std::string SelfPath() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return "evtrack";
  buf[n] = '\0';
  return buf;
}

std::vector<std::string> SplitSpaces(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string w;
  while (ss >> w) out.push_back(w);
  return out;
}

std::string ConfigPath(const std::string& out_dir) {
  if (!FLAGS_config.empty()) return FLAGS_config;
  // --collect / --job without --config: the sweep file recorded in DIR/sweep.json.
  std::string text;
  if (ReadTextFile(out_dir + "/sweep.json", &text).ok()) {
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_object() && j.contains("config") && j["config"].is_string())
      return j["config"].get<std::string>();
  }
  return "";
}

// False when DIR/sweep.json records a sweep whose job keys were made from the
// merged YAML text (a --tracker other than evtrack's): --collect / --job
// without --config then use the same keys.
bool RecordedCanonicalConfigs(const std::string& out_dir) {
  if (!FLAGS_config.empty()) return true;
  std::string text;
  if (!ReadTextFile(out_dir + "/sweep.json", &text).ok()) return true;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  return !(j.is_object() && j.contains("canonical_configs") && j["canonical_configs"].is_boolean() &&
           !j["canonical_configs"].get<bool>());
}

int Report(const SweepConfig& config, const std::string& out_dir, const SweepRunOptions& opts,
           const SweepSummary* summary) {
  std::vector<StudyRun> results;
  size_t missing = 0;
  Status s = summary ? CollectResults(summary->jobs, out_dir, &results, &missing)
                     : CollectResults(config, out_dir, &results, &missing);
  if (!s.ok()) return Fail("sweep", s.message());
  const SweepTables tables = BuildTables(config, results);
  s = WriteTables(tables, out_dir);
  if (!s.ok()) return Fail("sweep", s.message());
  std::string plots_note;
  std::vector<std::string> plot_files;
  if (FLAGS_plots) {
    std::vector<Trajectory> gts;
    for (const SweepSequence& seq : config.sequences) {
      Trajectory gt;
      if (!opts.load_groundtruth(config, seq, config.vary_sequence_seed ? config.sequence_seed : -1, &gt)
               .ok())
        gt = Trajectory();
      gts.push_back(gt);
    }
    std::string index;
    s = WritePlotIndex(config, out_dir, results, gts, &index);
    if (!s.ok()) return Fail("sweep", s.message());
    const std::string script = std::string(EVTRACK_SOURCE_DIR) + "/scripts/plot_sweep.py";
    const std::string log = out_dir + "/plots/plot.log";
    const int code = RunPlotScript("/usr/bin/python3", script, index, log);
    if (code == 0) {
      std::string text;
      ReadTextFile(log, &text);
      plot_files = SplitSpaces(text);
      plots_note = out_dir + "/plots/";
    } else if (code == 77) {
      plots_note =
          "skipped: /usr/bin/python3 has no matplotlib (install python3-matplotlib; see " + log + ")";
    } else {
      plots_note = "plot script failed with code " + std::to_string(code) + " (see " + log + ")";
    }
  } else {
    plots_note = "skipped (--noplots)";
  }
  const size_t errors = summary ? summary->errors : 0;
  if (FLAGS_json) {
    nlohmann::json j;
    j["sweep"] = config.name;
    j["out"] = out_dir;
    j["jobs_total"] = ExpandJobs(config).size();
    j["results"] = results.size();
    j["missing"] = missing;
    if (summary) {
      j["skipped"] = summary->skipped;
      j["ran"] = summary->ran;
      j["errors"] = summary->errors;
      j["error_messages"] = summary->error_messages;
    }
    j["table_ate"] = out_dir + "/table_ate.md";
    j["table_time"] = out_dir + "/table_time.md";
    if (!tables.lambda_md.empty()) j["table_lambda"] = out_dir + "/table_lambda.md";
    j["plots"] = plot_files;
    j["plots_note"] = plots_note;
    std::printf("%s\n", j.dump().c_str());
  } else {
    if (summary)
      std::printf("sweep '%s': %zu runs, %zu already finished, %zu run now, %zu errors\n\n",
                  config.name.c_str(), summary->total, summary->skipped, summary->ran, summary->errors);
    std::printf("%s\n", tables.ate_md.c_str());
    if (!tables.lambda_md.empty()) std::printf("%s\n", tables.lambda_md.c_str());
    std::printf("tables: %s/table_ate.md, table_ate.csv, table_time.md%s\n", out_dir.c_str(),
                tables.lambda_md.empty() ? "" : ", table_lambda.md");
    std::printf("plots:  %s\n", plots_note.c_str());
    if (missing) std::printf("missing: %zu run(s) without a result (re-run the sweep to resume)\n", missing);
  }
  if (summary)
    for (const std::string& m : summary->error_messages)
      std::fprintf(stderr, "evtrack sweep: run error: %s\n", m.c_str());
  return errors ? 1 : 0;
}

int RunSweepCommand(const std::vector<std::string>& args) {
  if (!args.empty()) return Fail("sweep", "unexpected argument '" + args[0] + "' (see evtrack sweep --help)");
  if (FLAGS_out.empty()) return Fail("sweep", "--out DIR is required");
  const std::string out_dir = fs::absolute(FLAGS_out).lexically_normal().string();
  const std::string config_path = ConfigPath(out_dir);
  if (config_path.empty()) return Fail("sweep", "--config configs/sweeps/X.yaml is required");
  SweepConfig config = SweepConfig::FromFile(config_path, {EVTRACK_SOURCE_DIR});
  if (FLAGS_trials > 0) config.trials = FLAGS_trials;
  if (FLAGS_duration > 0) config.duration_s = FLAGS_duration;

  SweepRunOptions opts;
  opts.out_dir = out_dir;
  opts.jobs = FLAGS_jobs;
  opts.progress = true;
  opts.tracker_command =
      FLAGS_tracker.empty() ? std::vector<std::string>{SelfPath(), "track"} : SplitSpaces(FLAGS_tracker);
  if (FLAGS_tracker.empty() && RecordedCanonicalConfigs(out_dir)) {
    // Validates every variant before any process starts, and makes the job
    // keys from the effective configs (see SweepConfig::canonicalize_config).
    config.canonicalize_config = [](const std::string& yaml, const std::string& where) {
      try {
        const StereoRig rig = sim::SimulatorOptions().Rig();
        return ToYamlString(TrackerConfig::FromString(yaml, where).EffectiveYaml(rig)) + "\n";
      } catch (const Error& e) {
        throw Error(std::string("sweep config: ") + e.what());
      }
    };
  }
  std::string why;
  if (!opts.Check(&why)) return Fail("sweep", why);

  if (FLAGS_emit_jobs) {
    std::vector<std::string> cmd = {SelfPath(), "sweep", "--config", fs::absolute(config.file).string(),
                                    "--out",    out_dir};
    if (FLAGS_trials > 0) cmd.insert(cmd.end(), {"--trials", std::to_string(FLAGS_trials)});
    if (FLAGS_duration > 0) cmd.insert(cmd.end(), {"--duration", FormatNumberLabel(FLAGS_duration)});
    if (!FLAGS_tracker.empty()) cmd.insert(cmd.end(), {"--tracker", FLAGS_tracker});
    size_t n = 0;
    const Status s = EmitJobs(config, out_dir, cmd, &n);
    if (!s.ok()) return Fail("sweep", s.message());
    if (FLAGS_json) {
      std::printf(
          "%s\n",
          nlohmann::json({{"jobs", n}, {"jobs_txt", out_dir + "/jobs.txt"}, {"slurm", out_dir + "/slurm.sh"}})
              .dump()
              .c_str());
    } else {
      std::printf(
          "%zu jobs written:\n  %s/jobs.txt   run with: parallel -j N < %s/jobs.txt\n"
          "  %s/slurm.sh   submit with: sbatch %s/slurm.sh\nthen: %s --collect\n",
          n, out_dir.c_str(), out_dir.c_str(), out_dir.c_str(), out_dir.c_str(), ShellQuote(cmd).c_str());
    }
    return 0;
  }
  if (FLAGS_job >= 0) {
    StudyRun r;
    const Status s = RunSingleJob(config, opts, static_cast<size_t>(FLAGS_job), &r);
    if (!s.ok()) return Fail("sweep", s.message());
    if (FLAGS_json) {
      std::printf("%s\n", r.ToJson().dump().c_str());
    } else {
      std::printf("job %d (%s, %s, trial %d): %s\n", FLAGS_job, r.sequence.c_str(), r.column.c_str(), r.trial,
                  r.failed ? ("failed: " + r.failure).c_str()
                           : ("ATE " + std::to_string(100 * r.errors.ate_rmse_m) + " cm").c_str());
    }
    return 0;
  }
  if (FLAGS_collect) return Report(config, out_dir, opts, nullptr);
  SweepSummary summary;
  const Status s = RunSweep(config, opts, &summary);
  if (!s.ok()) return Fail("sweep", s.message());
  return Report(config, out_dir, opts, &summary);
}

}  // namespace

EVTRACK_REGISTER_COMMAND(
    kSweep,
    {"sweep",
     "runs a matrix of tracker variants x sequences x trials, writes tables and plots",
     "evtrack sweep --config configs/sweeps/X.yaml --out DIR [--jobs N] [--trials N]\n"
     "    [--duration S] [--noplots] [--emit-jobs | --collect | --job N]\n\n"
     "Each run is a separate `evtrack track` process with the variant's effective config\n"
     "(base + overrides) written into its run folder. Finished runs are skipped on\n"
     "resume; results appear atomically. Writes DIR/table_ate.md/.csv, table_time.md,\n"
     "table_lambda.md (with a lambda_th axis) and DIR/plots/.",
     {"config", "out", "jobs", "emit_jobs", "collect", "job", "trials", "duration", "plots", "tracker"},
     &RunSweepCommand});

}  // namespace app
}  // namespace evtrack
