#pragma once
// Runs a sweep (solvers/study/sweep_config.h) as separate `evtrack track`
// processes, at most `jobs` at a time, under OUT:
//
//   OUT/sweep.json                       which sweep file, when
//   OUT/runs/<seq>/<column>/trial_<k>/   one finished run: config.yaml (effective
//                                        tracker config), log.txt, the tracker's
//                                        output, trajectory_aligned.txt, result.json
//   OUT/failed/<seq>/<column>/trial_<k>/ the last attempt of a run whose process
//                                        exited non-zero (re-run on resume)
//
// Atomicity: a run is produced in "<dir>.tmp.<pid>" and renamed to <dir>
// only after result.json is written, so a killed sweep (kill -9 included:
// its tracker processes die with it) leaves no half run that counts; the
// next sweep removes attempts whose sweep process is gone. Resume: a run
// whose result.json exists with the same job key (hash of effective config,
// sequence, seeds, durations, eval options) is skipped; a run folder with
// another key is stale and re-run (tests/apps/sweep_kill_test.cc kills a
// sweep at random points and checks the tables against an uninterrupted one).
// Out of space: when a run fails and fewer than 256 KiB are free, the sweep
// starts no new run, lets the running ones end and returns an error saying
// so; finished runs are kept. An output folder that cannot be created or
// written is an error before any run starts.
//
// The tracker command is a prefix (default {"evtrack", "track"}) so tests can
// substitute a script that honours the same CLI contract.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/trajectory.h"
#include "solvers/study/run_result.h"
#include "solvers/study/sweep_config.h"

namespace evtrack {

// Loads the ground truth of a sequence (default: OpenSequence(input) with the
// sweep's dataset/duration/sequence seed, or the sequence's groundtruth file).
using GroundTruthLoader =
    std::function<Status(const SweepConfig&, const SweepSequence&, int64_t sequence_seed, Trajectory*)>;
Status DefaultGroundTruthLoader(const SweepConfig& config, const SweepSequence& sequence,
                                int64_t sequence_seed, Trajectory* gt);

struct SweepRunOptions {
  std::string out_dir;
  int jobs = 1;
  std::vector<std::string> tracker_command = {"evtrack", "track"};
  bool progress = true;  // bar on a terminal, else one line per finished run on stderr
  GroundTruthLoader load_groundtruth = DefaultGroundTruthLoader;
  bool Check(std::string* why) const;
};

struct SweepSummary {
  size_t total = 0;
  size_t skipped = 0;  // already finished (resume)
  size_t ran = 0;      // finished now
  size_t errors = 0;   // process failures (not results)
  std::vector<std::string> error_messages;
  // The matrix as expanded when the sweep started (tracker configs read
  // then): tables of this sweep are built from exactly these jobs.
  std::vector<SweepJob> jobs;
};

// The argv of one run (tracker_command + the track CLI contract).
std::vector<std::string> TrackCommand(const SweepConfig& config, const SweepRunOptions& options,
                                      const SweepJob& job, const std::string& run_dir);

// True if OUT/<job.rel_dir>/result.json exists with job.key.
bool IsJobDone(const std::string& out_dir, const SweepJob& job, StudyRun* result = nullptr);

// Runs every job not yet done. Returns an error only for problems of the
// sweep itself (bad output folder, full disk, ground truth unreadable);
// failed runs are counted in *summary.
Status RunSweep(const SweepConfig& config, const SweepRunOptions& options, SweepSummary* summary);

// Runs one job in this process's child (for job lists / Slurm arrays).
Status RunSingleJob(const SweepConfig& config, const SweepRunOptions& options, size_t job_index,
                    StudyRun* result);

// Results of every finished job (in job order); *missing = jobs without one.
Status CollectResults(const SweepConfig& config, const std::string& out_dir, std::vector<StudyRun>* results,
                      size_t* missing);
// The same over a given job list (e.g. SweepSummary::jobs).
Status CollectResults(const std::vector<SweepJob>& jobs, const std::string& out_dir,
                      std::vector<StudyRun>* results, size_t* missing);

// Writes OUT/jobs.txt (one shell command per job: `parallel -j N < jobs.txt`)
// and OUT/slurm.sh (an sbatch array script). `sweep_command` is the prefix of
// a single-job command, e.g. {"/abs/evtrack", "sweep", "--config", "/abs/x.yaml",
// "--out", "/abs/OUT"}; " --job <i>" is appended.
Status EmitJobs(const SweepConfig& config, const std::string& out_dir,
                const std::vector<std::string>& sweep_command, size_t* count);

}  // namespace evtrack
