#include "solvers/study/sweep_runner.h"

#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/io/sequence.h"
#include "core/io/tum.h"
#include "core/progress.h"
#include "solvers/study/process.h"

namespace evtrack {

namespace fs = std::filesystem;

namespace {

std::string Num(double v) { return FormatNumberLabel(v); }

std::string LastLines(const std::string& path, int n) {
  std::string text;
  if (!ReadTextFile(path, &text).ok()) return "";
  size_t pos = text.size();
  while (pos > 0 && (text[pos - 1] == '\n')) --pos;
  int lines = 0;
  size_t start = pos;
  while (start > 0) {
    if (text[start - 1] == '\n' && ++lines == n) break;
    --start;
  }
  return text.substr(start, pos - start);
}

const SweepSequence& FindSequence(const SweepConfig& c, const std::string& name) {
  for (const SweepSequence& s : c.sequences)
    if (s.name == name) return s;
  throw Error("internal: sequence '" + name + "' not in the sweep");
}

using GtCache = std::map<std::pair<std::string, int64_t>, Trajectory>;

Status GroundTruthFor(const SweepConfig& c, const SweepRunOptions& o, const SweepJob& j, GtCache* cache,
                      const Trajectory** gt) {
  const auto key = std::make_pair(j.sequence, j.sequence_seed);
  auto it = cache->find(key);
  if (it == cache->end()) {
    Trajectory t;
    EVTRACK_RETURN_IF_ERROR(o.load_groundtruth(c, FindSequence(c, j.sequence), j.sequence_seed, &t));
    it = cache->emplace(key, std::move(t)).first;
  }
  *gt = &it->second;
  return Status::Ok();
}

// Removes "<dir>.tmp.<pid>" attempts left by sweeps that are gone (killed,
// or this process); attempts of a live sweep on the same folder are kept.
void RemoveStaleAttempts(const fs::path& final_dir) {
  std::error_code ec;
  const fs::path parent = final_dir.parent_path();
  if (!fs::exists(parent, ec)) return;
  const std::string prefix = final_dir.filename().string() + ".tmp.";
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    const bool owner_alive = pid > 0 && pid != getpid() && (kill(pid, 0) == 0 || errno == EPERM);
    if (!owner_alive) fs::remove_all(e.path(), ec);
  }
}

// Free bytes for unprivileged writers on the file system holding `dir`.
bool FreeBytes(const std::string& dir, uint64_t* bytes) {
  struct statvfs st;
  if (statvfs(dir.c_str(), &st) != 0) return false;
  *bytes = static_cast<uint64_t>(st.f_bavail) * st.f_frsize;
  return true;
}

// A sweep stops (keeping every finished run) when its disk is full: below
// this, failures are most likely the disk's, not the tracker's.
constexpr uint64_t kMinFreeBytes = 256 * 1024;

Status DiskFullError(const std::string& out_dir, uint64_t free_bytes, size_t finished) {
  return Status::Error(out_dir + ": the disk is full (" + std::to_string(free_bytes / 1024) +
                       " KiB free): the sweep stopped; the " + std::to_string(finished) +
                       " finished run(s) are kept. Free some space and rerun the same command to resume");
}

struct Attempt {
  SweepJob job;
  fs::path tmp, final_dir;
  std::chrono::steady_clock::time_point start;
};

// Prepares the temporary run folder of a job; returns the argv to run.
Status StartAttempt(const SweepConfig& c, const SweepRunOptions& o, const SweepJob& j, Attempt* a,
                    std::vector<std::string>* argv) {
  a->job = j;
  a->final_dir = fs::path(o.out_dir) / j.rel_dir;
  a->tmp = fs::path(a->final_dir.string() + ".tmp." + std::to_string(getpid()));
  std::error_code ec;
  RemoveStaleAttempts(a->final_dir);
  fs::create_directories(a->tmp, ec);
  if (ec) return Status::Error(a->tmp.string() + ": cannot create folder: " + ec.message());
  std::ofstream cfg(a->tmp / "config.yaml");
  cfg << "# effective tracker config of sweep '" << c.name << "', " << j.column << ", " << j.sequence
      << ", trial " << j.trial << "\n"
      << j.effective_config;
  cfg.close();
  if (!cfg) return Status::Error((a->tmp / "config.yaml").string() + ": cannot write");
  nlohmann::json job = {{"sequence", j.sequence}, {"variant", j.variant}, {"column", j.column},
                        {"trial", j.trial},       {"seed", j.seed},       {"key", j.key}};
  if (j.has_lambda) job["lambda_th"] = j.lambda_th;
  *argv = TrackCommand(c, o, j, a->tmp.string());
  job["command"] = *argv;
  std::ofstream(a->tmp / "job.json") << job.dump(2) << "\n";
  a->start = std::chrono::steady_clock::now();
  return Status::Ok();
}

void FillIdentity(const SweepConfig& c, const SweepJob& j, StudyRun* r) {
  r->sequence = j.sequence;
  r->variant = j.variant;
  r->column = j.column;
  r->has_lambda = j.has_lambda;
  r->trial = j.trial;
  r->seed = j.seed;
  r->key = j.key;
  r->rel_dir = j.rel_dir;
  r->lambda_known = false;
  if (j.has_lambda) {
    r->lambda_th = j.lambda_th;
    r->lambda_known = true;
  } else {
    try {
      const YAML::Node n = GetYamlPath(YAML::Load(j.effective_config), c.lambda_key);
      if (n.IsDefined() && n.IsScalar()) {
        r->lambda_th = n.as<double>();
        r->lambda_known = true;
      }
    } catch (const YAML::Exception&) {
    }
  }
}

// After the process ended: judge, write result.json, rename into place.
// Returns false (with *error) if the run is an error rather than a result.
bool FinishAttempt(const SweepConfig& c, const SweepRunOptions& o, const Attempt& a, int exit_code,
                   const Trajectory& gt, StudyRun* result, std::string* error) {
  std::error_code ec;
  const std::string log = (a.tmp / "log.txt").string();
  auto fail = [&](const std::string& why) {
    const fs::path failed =
        fs::path(o.out_dir) / "failed" / fs::path(a.job.rel_dir).lexically_relative("runs");
    fs::remove_all(failed, ec);
    fs::create_directories(failed.parent_path(), ec);
    fs::rename(a.tmp, failed, ec);
    *error = a.job.sequence + " / " + a.job.column + " / trial " + std::to_string(a.job.trial) + ": " + why +
             " (log: " + (failed / "log.txt").string() + ")";
    const std::string tail = LastLines((failed / "log.txt").string(), 3);
    if (!tail.empty()) *error += "\n    " + tail;
    return false;
  };
  if (exit_code < 0) return fail("not evaluated");
  if (exit_code != 0) return fail("tracker exited with code " + std::to_string(exit_code));
  StudyRun r;
  FillIdentity(c, a.job, &r);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a.start).count();
  const Status s = JudgeRun(a.tmp.string(), gt, c.eval, c.failed_lost_fraction, &r);
  if (!s.ok()) return fail(s.message());
  const Status w = WriteFileAtomic((a.tmp / "result.json").string(), r.ToJson().dump(2) + "\n");
  if (!w.ok()) return fail(w.message());
  if (fs::exists(a.final_dir, ec)) fs::remove_all(a.final_dir, ec);  // stale (other key)
  fs::rename(a.tmp, a.final_dir, ec);
  if (ec) return fail("cannot rename into place: " + ec.message());
  *result = r;
  (void)log;
  return true;
}

std::string DescribeResult(const StudyRun& r) {
  char buf[256];
  if (r.evaluated && !r.failed) {
    std::snprintf(buf, sizeof(buf), "ATE %.2f cm, %lld frames, %.1f s", 100 * r.errors.ate_rmse_m,
                  static_cast<long long>(r.stats.frames), r.wall_s);
  } else {
    std::snprintf(buf, sizeof(buf), "FAILED (%s), %.1f s", r.failure.c_str(), r.wall_s);
  }
  return buf;
}

}  // namespace

Status DefaultGroundTruthLoader(const SweepConfig& c, const SweepSequence& s, int64_t sequence_seed,
                                Trajectory* gt) {
  if (!s.groundtruth.empty()) return ReadTum(s.groundtruth, gt);
  SequenceOpenOptions opts;
  opts.dataset_config = c.dataset;
  opts.duration_s = c.duration_s;
  opts.seed = sequence_seed;
  std::unique_ptr<Sequence> seq;
  EVTRACK_RETURN_IF_ERROR(OpenSequence(s.input, opts, &seq));
  if (!seq->groundtruth())
    return Status::Error(s.input +
                         ": the sequence has no ground truth (give 'groundtruth:' in the sweep file)");
  *gt = *seq->groundtruth();
  return Status::Ok();
}

bool SweepRunOptions::Check(std::string* why) const {
  if (out_dir.empty()) {
    *why = "an output folder (--out) is required";
    return false;
  }
  if (jobs < 1) {
    *why = "--jobs must be >= 1";
    return false;
  }
  if (tracker_command.empty()) {
    *why = "empty tracker command";
    return false;
  }
  return true;
}

std::vector<std::string> TrackCommand(const SweepConfig& c, const SweepRunOptions& o, const SweepJob& j,
                                      const std::string& run_dir) {
  std::vector<std::string> argv = o.tracker_command;
  const SweepSequence& s = FindSequence(c, j.sequence);
  argv.insert(argv.end(), {"--config", run_dir + "/config.yaml", "--sequence", s.input, "--seed",
                           std::to_string(j.seed)});
  if (!c.dataset.empty()) argv.insert(argv.end(), {"--dataset", c.dataset});
  if (c.duration_s > 0) argv.insert(argv.end(), {"--duration", Num(c.duration_s)});
  if (c.start_s >= 0) argv.insert(argv.end(), {"--start", Num(c.start_s)});
  if (c.end_s >= 0) argv.insert(argv.end(), {"--end", Num(c.end_s)});
  if (j.sequence_seed >= 0) argv.insert(argv.end(), {"--sequence-seed", std::to_string(j.sequence_seed)});
  if (j.snapshots) {
    std::string at;
    for (double t : c.snapshot_at_s) at += (at.empty() ? "" : ",") + Num(t);
    argv.insert(argv.end(), {"--snapshot-at", at});
  }
  argv.insert(argv.end(), {"--out", run_dir});
  return argv;
}

bool IsJobDone(const std::string& out_dir, const SweepJob& job, StudyRun* result) {
  const fs::path p = fs::path(out_dir) / job.rel_dir / "result.json";
  std::string text;
  if (!ReadTextFile(p.string(), &text).ok()) return false;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) return false;
  StudyRun r;
  if (!StudyRun::FromJson(j, &r).ok() || r.key != job.key) return false;
  if (result) *result = r;
  return true;
}

namespace {

Status WriteSweepJson(const SweepConfig& c, const std::string& out_dir, size_t jobs) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return Status::Error(out_dir + ": cannot create folder: " + ec.message());
  if (access(out_dir.c_str(), W_OK) != 0)
    return Status::Error(out_dir + ": the output folder is not writable: " + std::strerror(errno));
  const std::time_t now = std::time(nullptr);
  char when[64];
  std::strftime(when, sizeof(when), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  nlohmann::json j = {{"name", c.name},
                      {"config", c.file},
                      {"jobs", jobs},
                      {"canonical_configs", static_cast<bool>(c.canonicalize_config)},
                      {"updated", when}};
  return WriteFileAtomic(out_dir + "/sweep.json", j.dump(2) + "\n");
}

}  // namespace

Status RunSweep(const SweepConfig& c, const SweepRunOptions& o, SweepSummary* summary) {
  std::string why;
  if (!o.Check(&why)) return Status::Error(why);
  const std::vector<SweepJob> jobs = ExpandJobs(c);
  EVTRACK_RETURN_IF_ERROR(WriteSweepJson(c, o.out_dir, jobs.size()));
  SweepSummary sum;
  sum.total = jobs.size();
  std::vector<const SweepJob*> pending;
  for (const SweepJob& j : jobs) {
    RemoveStaleAttempts(fs::path(o.out_dir) / j.rel_dir);  // of sweeps killed before
    if (IsJobDone(o.out_dir, j)) {
      ++sum.skipped;
    } else {
      pending.push_back(&j);
    }
  }
  // Start one run of each sequence first (round robin over sequences): a
  // built-in sequence is generated by the first `track` that needs it (into
  // the cache, under a lock), so different sequences generate in parallel.
  // The ground truth is read here after a run, from the cache.
  {
    std::map<std::string, std::vector<const SweepJob*>> by_seq;
    std::vector<std::string> order;
    for (const SweepJob* j : pending) {
      if (!by_seq.count(j->sequence)) order.push_back(j->sequence);
      by_seq[j->sequence].push_back(j);
    }
    std::vector<const SweepJob*> interleaved;
    for (size_t k = 0; interleaved.size() < pending.size(); ++k)
      for (const std::string& name : order)
        if (k < by_seq[name].size()) interleaved.push_back(by_seq[name][k]);
    pending = interleaved;
  }
  GtCache gts;
  const bool tty = isatty(fileno(stderr));
  ProgressBar bar("sweep " + c.name, static_cast<int64_t>(pending.size()), o.progress);
  std::map<pid_t, Attempt> running;
  size_t next = 0, done = 0;
  Status first_error;
  uint64_t free_bytes = 0;
  // After a failure: a full disk stops the sweep (no new runs; the ones in
  // flight finish), so a full disk never turns into a table of failed runs.
  auto disk_full = [&] { return FreeBytes(o.out_dir, &free_bytes) && free_bytes < kMinFreeBytes; };
  bool stop = false;
  while ((next < pending.size() && !stop) || !running.empty()) {
    while (!stop && next < pending.size() && static_cast<int>(running.size()) < o.jobs) {
      const SweepJob& j = *pending[next++];
      Attempt a;
      std::vector<std::string> argv;
      Status s = StartAttempt(c, o, j, &a, &argv);
      pid_t pid = -1;
      if (s.ok()) s = SpawnProcess(argv, (a.tmp / "log.txt").string(), &pid);
      if (!s.ok()) {
        ++sum.errors;
        sum.error_messages.push_back(j.sequence + " / " + j.column + " / trial " + std::to_string(j.trial) +
                                     ": " + s.message());
        ++done;
        if (disk_full()) stop = true;
        continue;
      }
      running.emplace(pid, std::move(a));
    }
    if (running.empty()) continue;
    pid_t pid;
    int code;
    if (!WaitAnyChild(&pid, &code)) break;
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const Attempt a = std::move(it->second);
    running.erase(it);
    ++done;
    const Trajectory* gt = nullptr;
    const Status gs = code == 0 ? GroundTruthFor(c, o, a.job, &gts, &gt) : Status::Ok();
    StudyRun r;
    std::string error;
    if (!gs.ok()) {
      FinishAttempt(c, o, a, -1, Trajectory(), &r, &error);
      error = a.job.sequence + ": ground truth: " + gs.message();
      ++sum.errors;
      sum.error_messages.push_back(error);
    } else if (FinishAttempt(c, o, a, code, gt ? *gt : Trajectory(), &r, &error)) {
      ++sum.ran;
      if (o.progress && !tty)
        std::fprintf(stderr, "[%zu/%zu] %s %s trial %d: %s\n", done, pending.size(), a.job.sequence.c_str(),
                     a.job.column.c_str(), a.job.trial, DescribeResult(r).c_str());
    } else {
      ++sum.errors;
      sum.error_messages.push_back(error);
      if (o.progress && !tty)
        std::fprintf(stderr, "[%zu/%zu] ERROR %s\n", done, pending.size(), error.c_str());
      if (disk_full()) stop = true;
    }
    bar.Update(static_cast<int64_t>(done));
  }
  bar.Finish();
  if (stop) return DiskFullError(o.out_dir, free_bytes, sum.skipped + sum.ran);
  sum.jobs = jobs;
  *summary = sum;
  return Status::Ok();
}

Status RunSingleJob(const SweepConfig& c, const SweepRunOptions& o, size_t job_index, StudyRun* result) {
  std::string why;
  if (!o.Check(&why)) return Status::Error(why);
  const std::vector<SweepJob> jobs = ExpandJobs(c);
  if (job_index >= jobs.size())
    return Status::Error("--job " + std::to_string(job_index) + ": the sweep has " +
                         std::to_string(jobs.size()) + " jobs (0.." + std::to_string(jobs.size() - 1) + ")");
  const SweepJob& j = jobs[job_index];
  if (IsJobDone(o.out_dir, j, result)) return Status::Ok();
  GtCache gts;
  const Trajectory* gt;
  EVTRACK_RETURN_IF_ERROR(GroundTruthFor(c, o, j, &gts, &gt));
  Attempt a;
  std::vector<std::string> argv;
  EVTRACK_RETURN_IF_ERROR(StartAttempt(c, o, j, &a, &argv));
  const int code = RunProcess(argv, (a.tmp / "log.txt").string());
  std::string error;
  if (!FinishAttempt(c, o, a, code < 0 ? 127 : code, *gt, result, &error)) return Status::Error(error);
  return Status::Ok();
}

Status CollectResults(const SweepConfig& c, const std::string& out_dir, std::vector<StudyRun>* results,
                      size_t* missing) {
  return CollectResults(ExpandJobs(c), out_dir, results, missing);
}

Status CollectResults(const std::vector<SweepJob>& jobs, const std::string& out_dir,
                      std::vector<StudyRun>* results, size_t* missing) {
  results->clear();
  *missing = 0;
  for (const SweepJob& j : jobs) {
    StudyRun r;
    if (IsJobDone(out_dir, j, &r)) {
      results->push_back(r);
    } else {
      ++*missing;
    }
  }
  return Status::Ok();
}

Status EmitJobs(const SweepConfig& c, const std::string& out_dir, const std::vector<std::string>& cmd,
                size_t* count) {
  const std::vector<SweepJob> jobs = ExpandJobs(c);
  EVTRACK_RETURN_IF_ERROR(WriteSweepJson(c, out_dir, jobs.size()));
  std::ostringstream list;
  for (const SweepJob& j : jobs) {
    std::vector<std::string> argv = cmd;
    argv.insert(argv.end(), {"--job", std::to_string(j.index)});
    list << ShellQuote(argv) << "\n";
  }
  EVTRACK_RETURN_IF_ERROR(WriteFileAtomic(out_dir + "/jobs.txt", list.str()));
  std::ostringstream sh;
  std::vector<std::string> argv = cmd;
  sh << "#!/bin/bash\n"
     << "# Slurm array for sweep '" << c.name << "' (" << jobs.size() << " runs). Submit: sbatch " << out_dir
     << "/slurm.sh\n"
     << "# Then build the tables: " << ShellQuote(cmd) << " --collect\n"
     << "#SBATCH --job-name=evtrack-" << SafeLabel(c.name) << "\n"
     << "#SBATCH --array=0-" << (jobs.empty() ? 0 : jobs.size() - 1) << "\n"
     << "#SBATCH --cpus-per-task=1\n"
     << "#SBATCH --output=" << out_dir << "/slurm-%A_%a.log\n"
     << "set -euo pipefail\n"
     << ShellQuote(argv) << " --job \"${SLURM_ARRAY_TASK_ID}\"\n";
  EVTRACK_RETURN_IF_ERROR(WriteFileAtomic(out_dir + "/slurm.sh", sh.str()));
  std::error_code ec;
  fs::permissions(out_dir + "/slurm.sh", fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add,
                  ec);
  *count = jobs.size();
  return Status::Ok();
}

}  // namespace evtrack
