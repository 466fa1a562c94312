// The sweep machinery end to end with a fake tracker (a script honouring the
// `evtrack track` CLI contract): matrix expansion, parallel runs, atomic
// results, resume, failures, tables, job lists.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include "core/sim/simulator.h"
#include "solvers/study/sweep_runner.h"
#include "solvers/study/tables.h"
#include "solvers/tracker_config.h"
#include "study_test_util.h"

namespace evtrack {
namespace {

namespace fs = std::filesystem;
using namespace study_test;
using ::testing::HasSubstr;

struct Fixture {
  std::string dir, gt_path, fake, calls;
};

Fixture MakeFixture(const std::string& name) {
  Fixture f;
  f.dir = FreshDir(name);
  f.gt_path = f.dir + "/gt.txt";
  EXPECT_TRUE(WriteTum(f.gt_path, GroundTruth()).ok());
  f.fake = WriteFakeTracker(f.dir);
  f.calls = f.dir + "/calls.txt";
  setenv("FAKE_TRACK_CALLS", f.calls.c_str(), 1);
  WriteText(f.dir + "/a.yaml", "noise: 0.01\n");
  WriteText(f.dir + "/b.yaml", "noise: 0.02\n");
  WriteText(f.dir + "/c.yaml", "noise: 0.04\n");
  WriteText(f.dir + "/lossy.yaml", "noise: 0.01\nlost_every: 5\n");
  WriteText(f.dir + "/boom.yaml", "exit_code: 3\n");
  WriteText(f.dir + "/tsem.yaml", "policy:\n  name: tsem\n  lambda_threshold: 31\n");
  return f;
}

SweepConfig TinyConfig(const Fixture& f, const std::string& variants_yaml, const std::string& extra = "") {
  const std::string text =
      "name: tiny\ntrials: 2\nseed: 1\nsequences:\n  - {name: seqA, input: " + f.gt_path +
      ", groundtruth: " + f.gt_path + "}\nvariants:\n" + variants_yaml + extra;
  WriteText(f.dir + "/sweep.yaml", text);
  return SweepConfig::FromFile(f.dir + "/sweep.yaml");
}

SweepRunOptions Options(const Fixture& f, int jobs = 2) {
  SweepRunOptions o;
  o.out_dir = f.dir + "/out";
  o.jobs = jobs;
  o.tracker_command = {"/bin/sh", f.fake};
  o.progress = false;
  return o;
}

const char* kFourVariants =
    "  - {name: A, config: a.yaml}\n"
    "  - {name: B, config: b.yaml}\n"
    "  - {name: C, config: c.yaml}\n"
    "  - {name: Lossy, config: lossy.yaml}\n";

TEST(StudySweep, ExpandsTheMatrixWithOverridesAndLambdaAxis) {
  const Fixture f = MakeFixture("expand");
  const SweepConfig c =
      TinyConfig(f,
                 "  - {name: A, config: a.yaml, overrides: {noise: 0.5, tracker.max_iterations: 7}}\n"
                 "  - {name: T, config: tsem.yaml}\n",
                 "lambda_th: [10, 31.5]\nlambda_variants: [T]\n");
  const std::vector<SweepJob> jobs = ExpandJobs(c);
  ASSERT_EQ(jobs.size(), 2u * (1 + 2));  // trials x (A + T@10 + T@31.5)
  EXPECT_EQ(jobs[0].column, "A");
  EXPECT_EQ(jobs[0].seed, 1);
  EXPECT_EQ(jobs[1].seed, 2);
  EXPECT_THAT(jobs[0].effective_config, HasSubstr("noise: 0.5"));
  EXPECT_THAT(jobs[0].effective_config, HasSubstr("max_iterations: 7"));
  EXPECT_EQ(jobs[2].column, "T@lambda=10");
  EXPECT_THAT(jobs[2].effective_config, HasSubstr("lambda_threshold: 10"));
  EXPECT_THAT(jobs[2].effective_config, HasSubstr("name: tsem"));
  EXPECT_EQ(jobs[4].column, "T@lambda=31.5");
  EXPECT_EQ(jobs[4].rel_dir, "runs/seqA/T@lambda=31.5/trial_0");
  EXPECT_NE(jobs[0].key, jobs[1].key);
  EXPECT_NE(jobs[2].key, jobs[4].key);
  // Same config, same keys (resume depends on it).
  EXPECT_EQ(ExpandJobs(c)[3].key, jobs[3].key);
}

// With evtrack's own canonical form (what `evtrack sweep` sets), a config that
// differs only in form (key order, a default written out) gives the same job
// key and config.yaml; a changed value gives another key; a bad key is an
// error naming the variant and the key before anything runs.
TEST(StudySweep, JobKeysComeFromTheEffectiveTrackerConfig) {
  const Fixture f = MakeFixture("canonical");
  WriteText(f.dir + "/t1.yaml", "name: x\npolicy: {name: ts}\ntracker: {max_points: 2000}\n");
  WriteText(f.dir + "/t2.yaml",
            "tracker: {max_points: 2000, loss: huber}\npolicy: {name: ts}\nname: x\n"
            "representations: {ts: {}}\n");
  WriteText(f.dir + "/t3.yaml", "name: x\npolicy: {name: ts}\ntracker: {max_points: 1500}\n");
  WriteText(f.dir + "/t4.yaml", "name: x\npolicy: {name: ts}\ntracker: {max_pointz: 1500}\n");
  const auto canonical = [](const std::string& yaml, const std::string& where) {
    return ToYamlString(TrackerConfig::FromString(yaml, where).EffectiveYaml(sim::SimulatorOptions().Rig())) +
           "\n";
  };
  SweepConfig c = TinyConfig(f,
                             "  - {name: T1, config: t1.yaml}\n  - {name: T2, config: t2.yaml}\n"
                             "  - {name: T3, config: t3.yaml}\n");
  c.canonicalize_config = canonical;
  const std::vector<SweepJob> jobs = ExpandJobs(c);
  ASSERT_EQ(jobs.size(), 6u);  // 3 variants x 2 trials
  ASSERT_EQ(jobs[0].column, "T1");
  ASSERT_EQ(jobs[2].column, "T2");
  ASSERT_EQ(jobs[4].column, "T3");
  // The column is not part of the key; form does not matter, values do.
  EXPECT_EQ(jobs[0].effective_config, jobs[2].effective_config);
  EXPECT_EQ(jobs[0].key, jobs[2].key);
  EXPECT_NE(jobs[0].key, jobs[4].key);
  // Every default is written out (a key the files never mention).
  EXPECT_THAT(jobs[0].effective_config, HasSubstr("decay_s"));
  // Without the canonical form the raw merged texts differ.
  c.canonicalize_config = nullptr;
  const std::vector<SweepJob> raw = ExpandJobs(c);
  EXPECT_NE(raw[0].key, raw[2].key);

  SweepConfig bad = TinyConfig(f, "  - {name: T4, config: t4.yaml}\n");
  bad.canonicalize_config = canonical;
  try {
    ExpandJobs(bad);
    FAIL() << "a misspelt key was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("variant 'T4'"));
    EXPECT_THAT(e.what(), HasSubstr("max_pointz"));
  }
}

TEST(StudySweep, TrialsVaryTrackerSeedAndOptionallySequenceSeedInTheTrackCommand) {
  const Fixture f = MakeFixture("seeds");
  SweepConfig c =
      TinyConfig(f, "  - {name: A, config: a.yaml}\n",
                 "vary_sequence_seed: true\nsequence_seed: 7\nduration_s: 2.5\nsnapshot_at_s: [0.5, 1]\n");
  const std::vector<SweepJob> jobs = ExpandJobs(c);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].sequence_seed, 7);
  EXPECT_EQ(jobs[1].sequence_seed, 8);
  SweepRunOptions o = Options(f);
  o.tracker_command = {"evtrack", "track"};
  const std::vector<std::string> argv = TrackCommand(c, o, jobs[0], "/r");
  EXPECT_THAT(argv, ::testing::ElementsAre("evtrack", "track", "--config", "/r/config.yaml", "--sequence",
                                           f.gt_path, "--seed", "1", "--duration", "2.5", "--sequence-seed",
                                           "7", "--snapshot-at", "0.5,1", "--out", "/r"));
  // Only trial 0 takes snapshots.
  EXPECT_THAT(TrackCommand(c, o, jobs[1], "/r"), ::testing::Not(::testing::Contains("--snapshot-at")));
  c.vary_sequence_seed = false;
  EXPECT_EQ(ExpandJobs(c)[1].sequence_seed, -1);
  EXPECT_NE(ExpandJobs(c)[1].key, jobs[1].key);
}

TEST(StudySweep, BadSweepFilesNameFileAndKey) {
  const Fixture f = MakeFixture("badcfg");
  try {
    TinyConfig(f, "  - {name: A, config: missing.yaml}\n");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("sweep.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("variants[0].config"));
  }
  try {
    TinyConfig(f, "  - {name: A, config: a.yaml, colour: red}\n");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("variants[0].colour"));
  }
  try {
    TinyConfig(f, "  - {name: A, config: a.yaml}\n", "failed_lost_fraction: 2\n");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("failed_lost_fraction"));
  }
  // An override through a scalar cannot be applied.
  const SweepConfig c = TinyConfig(f, "  - {name: A, config: a.yaml, overrides: {noise.x: 1}}\n");
  try {
    ExpandJobs(c);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'noise.x'"));
  }
}

TEST(StudySweep, TinySweepRunsEndToEndWithTablesAndBoldMarks) {
  const Fixture f = MakeFixture("tiny");
  const SweepConfig c = TinyConfig(f, kFourVariants);
  const SweepRunOptions o = Options(f);
  SweepSummary s;
  ASSERT_TRUE(RunSweep(c, o, &s).ok());
  EXPECT_EQ(s.total, 8u);
  EXPECT_EQ(s.ran, 8u);
  EXPECT_EQ(s.errors, 0u);
  EXPECT_EQ(CountLines(f.calls), 8);

  std::vector<StudyRun> results;
  size_t missing = 1;
  ASSERT_TRUE(CollectResults(c, o.out_dir, &results, &missing).ok());
  EXPECT_EQ(missing, 0u);
  ASSERT_EQ(results.size(), 8u);
  // Variant A, seed 1 and 2: +-1 cm and +-2 cm of jitter.
  EXPECT_NEAR(100 * results[0].errors.ate_rmse_m, 1.0, 0.02);
  EXPECT_NEAR(100 * results[1].errors.ate_rmse_m, 2.0, 0.04);
  EXPECT_FALSE(results[0].failed);
  EXPECT_EQ(results[0].stats.frames, 201);
  EXPECT_EQ(results[0].stats.em_frames, 50);
  EXPECT_NEAR(results[0].stats.ts_build_ms.Mean(), 4.0, 1e-12);
  EXPECT_NEAR(results[0].realtime_factor, 2.5, 1e-12);
  // Lossy loses 40 of 201 frames (19.9% > 10%): failed, shown, not averaged.
  EXPECT_TRUE(results[6].failed);
  EXPECT_THAT(results[6].failure, HasSubstr("lost 40 of 201 frames"));
  EXPECT_TRUE(fs::exists(o.out_dir + "/runs/seqA/A/trial_0/config.yaml"));
  EXPECT_TRUE(fs::exists(o.out_dir + "/runs/seqA/A/trial_0/trajectory_aligned.txt"));

  const SweepTables t = BuildTables(c, results);
  ASSERT_TRUE(WriteTables(t, o.out_dir).ok());
  const std::string md = ReadAll(o.out_dir + "/table_ate.md");
  EXPECT_THAT(md, HasSubstr("| Sequence | A | B | C | Lossy |"));
  // A: mean(1, 2) = 1.5, B: 3.0, C: 6.0; the two lowest bold.
  EXPECT_THAT(md, HasSubstr("| seqA | **1.5** | **3.0** | 6.0 | failed (2 failed) |"));
  const std::string csv = ReadAll(o.out_dir + "/table_ate.csv");
  EXPECT_EQ(CountLines(o.out_dir + "/table_ate.csv"), 1 + 4);
  EXPECT_THAT(csv, HasSubstr("seqA,Lossy,2,2,2,,,,40.00"));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(csv, m, std::regex("seqA,C,2,2,0,([0-9.]+),([0-9.]+),([0-9.]+)")));
  EXPECT_NEAR(std::stod(m[1]), 6.0, 0.1);
  EXPECT_NEAR(std::stod(m[2]), std::sqrt(8.0), 0.1);  // sample std of {4, 8}
  EXPECT_NEAR(std::stod(m[3]), 6.0, 0.1);
  const std::string time = ReadAll(o.out_dir + "/table_time.md");
  EXPECT_THAT(time, HasSubstr("| tracker | 2.00 +- 0.00 |"));
  EXPECT_THAT(time, HasSubstr("| TS creation | 4.00 +- 0.00 |"));
  EXPECT_THAT(time, HasSubstr("| EM creation | 0.25 +- 0.00 |"));
  EXPECT_FALSE(fs::exists(o.out_dir + "/table_lambda.md"));
}

TEST(StudySweep, ResumingRerunsNothingFinishedAndIgnoresHalfRuns) {
  const Fixture f = MakeFixture("resume");
  SweepConfig c = TinyConfig(f, "  - {name: A, config: a.yaml}\n  - {name: B, config: b.yaml}\n");
  const SweepRunOptions o = Options(f);
  SweepSummary s;
  ASSERT_TRUE(RunSweep(c, o, &s).ok());
  ASSERT_EQ(s.ran, 4u);
  ASSERT_EQ(CountLines(f.calls), 4);
  const auto stamp = fs::last_write_time(o.out_dir + "/runs/seqA/A/trial_0/result.json");

  // Again: nothing runs.
  ASSERT_TRUE(RunSweep(c, o, &s).ok());
  EXPECT_EQ(s.skipped, 4u);
  EXPECT_EQ(s.ran, 0u);
  EXPECT_EQ(CountLines(f.calls), 4);
  EXPECT_EQ(fs::last_write_time(o.out_dir + "/runs/seqA/A/trial_0/result.json"), stamp);

  // A killed run: a temporary folder with half its output, and a run folder
  // without result.json. Neither counts; exactly those two run again.
  fs::remove(o.out_dir + "/runs/seqA/B/trial_1/result.json");
  fs::create_directories(o.out_dir + "/runs/seqA/B/trial_0.tmp.424242");
  WriteText(o.out_dir + "/runs/seqA/B/trial_0.tmp.424242/trajectory.txt", "100.0 1 2");
  fs::remove_all(o.out_dir + "/runs/seqA/B/trial_0");
  std::vector<StudyRun> results;
  size_t missing = 0;
  ASSERT_TRUE(CollectResults(c, o.out_dir, &results, &missing).ok());
  EXPECT_EQ(missing, 2u);
  ASSERT_TRUE(RunSweep(c, o, &s).ok());
  EXPECT_EQ(s.skipped, 2u);
  EXPECT_EQ(s.ran, 2u);
  EXPECT_EQ(CountLines(f.calls), 6);
  EXPECT_FALSE(fs::exists(o.out_dir + "/runs/seqA/B/trial_0.tmp.424242"));
  EXPECT_TRUE(IsJobDone(o.out_dir, ExpandJobs(c)[2]));

  // Changing one variant's config re-runs only that variant (its key changed).
  WriteText(f.dir + "/sweep.yaml", ReadAll(f.dir + "/sweep.yaml") + "");
  c.variants[1].overrides = YAML::Load("{noise: 0.03}");
  ASSERT_TRUE(RunSweep(c, o, &s).ok());
  EXPECT_EQ(s.skipped, 2u);
  EXPECT_EQ(s.ran, 2u);
  ASSERT_TRUE(CollectResults(c, o.out_dir, &results, &missing).ok());
  ASSERT_EQ(results.size(), 4u);
  EXPECT_NEAR(100 * results[2].errors.ate_rmse_m, 3.0, 0.06);
}

TEST(StudySweep, ProcessFailuresAreReportedKeptAsideAndRetried) {
  const Fixture f = MakeFixture("boom");
  const SweepConfig c = TinyConfig(f, "  - {name: A, config: a.yaml}\n  - {name: Boom, config: boom.yaml}\n");
  const SweepRunOptions o = Options(f, 1);
  SweepSummary s;
  ASSERT_TRUE(RunSweep(c, o, &s).ok());
  EXPECT_EQ(s.ran, 2u);
  EXPECT_EQ(s.errors, 2u);
  ASSERT_EQ(s.error_messages.size(), 2u);
  EXPECT_THAT(s.error_messages[0], HasSubstr("exited with code 3"));
  EXPECT_THAT(s.error_messages[0], HasSubstr("failing on purpose"));
  EXPECT_TRUE(fs::exists(o.out_dir + "/failed/seqA/Boom/trial_0/log.txt"));
  EXPECT_FALSE(fs::exists(o.out_dir + "/runs/seqA/Boom/trial_0"));
  std::vector<StudyRun> results;
  size_t missing = 0;
  ASSERT_TRUE(CollectResults(c, o.out_dir, &results, &missing).ok());
  EXPECT_EQ(missing, 2u);
  const SweepTables t = BuildTables(c, results);
  EXPECT_THAT(t.ate_md, HasSubstr("| seqA | **1.5** | - [0/2 runs] |"));
  // Resume retries only the failed runs.
  ASSERT_TRUE(RunSweep(c, o, &s).ok());
  EXPECT_EQ(s.skipped, 2u);
  EXPECT_EQ(s.errors, 2u);
}

TEST(StudySweep, LagTableShowsTheFittedTimeOffsetPerSequenceAndVariant) {
  const Fixture f = MakeFixture("lag");
  WriteText(f.dir + "/late.yaml", "noise: 0\nlag_s: 0.0213\n");
  WriteText(f.dir + "/early.yaml", "noise: 0\nlag_s: -0.007\n");
  const SweepConfig c =
      TinyConfig(f, "  - {name: Late, config: late.yaml}\n  - {name: Early, config: early.yaml}\n");
  EXPECT_TRUE(c.eval.fit_time_offset);  // the sweep's default
  const SweepRunOptions o = Options(f);
  SweepSummary s;
  ASSERT_TRUE(RunSweep(c, o, &s).ok());
  std::vector<StudyRun> results;
  size_t missing = 1;
  ASSERT_TRUE(CollectResults(c, o.out_dir, &results, &missing).ok());
  ASSERT_EQ(results.size(), 4u);
  ASSERT_TRUE(results[0].errors.has_time_offset);  // read back from result.json
  EXPECT_NEAR(results[0].errors.time_offset.time_offset_s, 0.0213, 1e-9);
  EXPECT_NEAR(results[2].errors.time_offset.time_offset_s, -0.007, 1e-9);
  EXPECT_GT(results[0].errors.ate_rmse_m, 0.002);
  EXPECT_LT(results[0].errors.time_offset.ate_rmse_m_at_offset, 1e-4);
  const SweepTables t = BuildTables(c, results);
  EXPECT_THAT(t.ate_md, HasSubstr("## Lag [ms]"));
  EXPECT_THAT(t.ate_md, HasSubstr("| seqA | 21.3 +- 0.0 | -7.0 +- 0.0 |"));
  EXPECT_THAT(t.ate_md, HasSubstr("## ATE at the fitted lag [cm]"));
  EXPECT_THAT(t.ate_csv, HasSubstr(",21.3000,0.0000,2,0,"));
  // Off: no lag fitted, no lag tables.
  const SweepConfig off =
      TinyConfig(f, "  - {name: Late, config: late.yaml}\n", "eval: {fit_time_offset: false}\n");
  EXPECT_FALSE(off.eval.fit_time_offset);
  EXPECT_THAT(BuildTables(off, {}).ate_md, ::testing::Not(HasSubstr("## Lag [ms]")));
  try {
    TinyConfig(f, "  - {name: Late, config: late.yaml}\n", "eval: {time_offset_range_s: -1}\n");
    ADD_FAILURE() << "a negative time_offset_range_s was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("time_offset_range_s"));
  }
}

TEST(StudySweep, LambdaTableCountsBestScores) {
  const Fixture f = MakeFixture("lambda");
  const std::string text = "name: lam\ntrials: 1\nsequences:\n  - {name: s1, input: " + f.gt_path +
                           ", groundtruth: " + f.gt_path + "}\n  - {name: s2, input: " + f.gt_path +
                           ", groundtruth: " + f.gt_path +
                           "}\nvariants:\n  - {name: TSEM, config: tsem.yaml}\nlambda_th: [10, 20, 40]\n";
  WriteText(f.dir + "/lam.yaml", text);
  const SweepConfig c = SweepConfig::FromFile(f.dir + "/lam.yaml");
  const SweepRunOptions o = Options(f);
  SweepSummary s;
  ASSERT_TRUE(RunSweep(c, o, &s).ok());
  ASSERT_EQ(s.ran, 6u);
  std::vector<StudyRun> results;
  size_t missing = 0;
  ASSERT_TRUE(CollectResults(c, o.out_dir, &results, &missing).ok());
  EXPECT_TRUE(results[0].lambda_known);
  EXPECT_NEAR(results[0].lambda_th, 10, 0);
  const SweepTables t = BuildTables(c, results);
  // noise = lambda / 1000 m, seed 1: ATE 1, 2, 4 cm.
  EXPECT_THAT(t.lambda_md, HasSubstr("| Sequence (lambda_th) | 10 | 20 | 40 |"));
  EXPECT_THAT(t.lambda_md, HasSubstr("| s1 | **1.0** | **2.0** | 4.0 |"));
  EXPECT_THAT(t.lambda_md, HasSubstr("| Count of best score | **2** | **2** | 0 |"));
  EXPECT_THAT(t.ate_md, HasSubstr("| Sequence | TSEM@lambda=10 | TSEM@lambda=20 | TSEM@lambda=40 |"));
}

TEST(StudySweep, EmitsJobListAndSlurmArrayAndRunsSingleJobs) {
  const Fixture f = MakeFixture("emit");
  const SweepConfig c = TinyConfig(f, "  - {name: A, config: a.yaml}\n  - {name: B, config: b.yaml}\n");
  const SweepRunOptions o = Options(f);
  size_t n = 0;
  ASSERT_TRUE(
      EmitJobs(c, o.out_dir, {"/x/evtrack", "sweep", "--config", c.file, "--out", o.out_dir}, &n).ok());
  EXPECT_EQ(n, 4u);
  EXPECT_EQ(CountLines(o.out_dir + "/jobs.txt"), 4);
  EXPECT_THAT(ReadAll(o.out_dir + "/jobs.txt"), HasSubstr("/x/evtrack sweep --config " + c.file));
  EXPECT_THAT(ReadAll(o.out_dir + "/jobs.txt"), HasSubstr("--job 3\n"));
  const std::string slurm = ReadAll(o.out_dir + "/slurm.sh");
  EXPECT_THAT(slurm, HasSubstr("#SBATCH --array=0-3"));
  EXPECT_THAT(slurm, HasSubstr("--job \"${SLURM_ARRAY_TASK_ID}\""));
  // What a job-list line does: one job, atomically, skipped when done.
  StudyRun r;
  ASSERT_TRUE(RunSingleJob(c, o, 3, &r).ok());
  EXPECT_EQ(r.column, "B");
  EXPECT_EQ(r.trial, 1);
  EXPECT_NEAR(100 * r.errors.ate_rmse_m, 4.0, 0.08);
  ASSERT_TRUE(RunSingleJob(c, o, 3, &r).ok());
  EXPECT_EQ(CountLines(f.calls), 1);
  EXPECT_FALSE(RunSingleJob(c, o, 4, &r).ok());
  std::vector<StudyRun> results;
  size_t missing = 0;
  ASSERT_TRUE(CollectResults(c, o.out_dir, &results, &missing).ok());
  EXPECT_EQ(results.size(), 1u);
  EXPECT_EQ(missing, 3u);
}

TEST(StudyTables, TwoLowestMaskSharesTies) {
  using V = std::vector<std::optional<double>>;
  EXPECT_THAT(TwoLowestMask(V{4.7, 4.0, 3.9, 3.7, 4.1}),
              ::testing::ElementsAre(false, false, true, true, false));
  EXPECT_THAT(TwoLowestMask(V{3.4, 3.44, 3.6, std::nullopt}),
              ::testing::ElementsAre(true, true, false, false));
  EXPECT_THAT(TwoLowestMask(V{4.6, 4.6, 4.6, 4.5, 4.4}),
              ::testing::ElementsAre(false, false, false, true, true));
  EXPECT_THAT(TwoLowestMask(V{std::nullopt, 2.0}), ::testing::ElementsAre(false, true));
}

TEST(StudyFrames, FrameCsvErrorsNameFileAndLine) {
  const std::string d = FreshDir("frames");
  auto write = [&](const std::vector<FrameRecord>& rows, const std::string& tail) {
    std::ostringstream s;
    WriteFrameCsvHeader(s);
    for (const FrameRecord& r : rows) WriteFrameCsvRow(r, s);
    WriteText(d + "/frames.csv", s.str() + tail);
  };
  FrameRecord a, b;
  a.iterations = 3;
  a.solve_ms = 2.5;
  b.iterations = 5;
  b.solve_ms = 3.5;
  b.lost = true;
  // A third line whose 'iterations' cell is not a number.
  std::ostringstream bad;
  WriteFrameCsvRow(a, bad);
  std::string line = bad.str();
  const size_t col =
      std::find(FrameCsvColumns().begin(), FrameCsvColumns().end(), "iterations") - FrameCsvColumns().begin();
  size_t pos = 0;
  for (size_t i = 0; i < col; ++i) pos = line.find(',', pos) + 1;
  line.replace(pos, line.find(',', pos) - pos, "x");
  write({a}, line);
  FrameStats s;
  const Status st = ReadFrameStats(d + "/frames.csv", &s);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("frames.csv:3"));
  EXPECT_THAT(st.message(), HasSubstr("'iterations'"));
  write({a, b}, "");
  ASSERT_TRUE(ReadFrameStats(d + "/frames.csv", &s).ok());
  EXPECT_EQ(s.frames, 2);
  EXPECT_EQ(s.lost_frames, 1);
  EXPECT_NEAR(s.iterations.Mean(), 4.0, 1e-12);
  EXPECT_NEAR(s.solve_ms.Std(), std::sqrt(0.5), 1e-12);
  // A frames.csv without a schema column is an error naming it, not a 0.
  WriteText(d + "/frames.csv", "t,iterations,solve_ms,lost\n1.0,3,2.5,0\n");
  const Status missing = ReadFrameStats(d + "/frames.csv", &s);
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.message(), HasSubstr("column 'representation' is missing"));
}

}  // namespace
}  // namespace evtrack
