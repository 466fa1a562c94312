// Behaviour pinned across refactors: tests/data/baseline/{ts,tsem4000}.yaml
// are frozen copies of the two tracker configs, and the trajectories beside
// them were recorded with them (seed 1, built-in simu_office_planar, 10 s)
// by the code before the odometry-core refactor (commit 4e5b2d4). The same
// config and seed must give the same poses (1e-6 m / 1e-6 rad) over the
// first 2 s and an ATE within 2 % over the whole 10 s. A change that moves
// them on purpose re-records them in a commit that says why.
#include <gtest/gtest.h>

#include "core/eval/trajectory_error.h"
#include "core/io/sequence.h"
#include "core/io/tum.h"
#include "core/time.h"
#include "solvers/pipeline.h"

namespace evtrack {
namespace {

const std::string kData = std::string(EVTRACK_SOURCE_DIR) + "/tests/data/baseline/";

void CheckAgainstRecording(const std::string& variant) {
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenSequence("simu_office_planar", SequenceOpenOptions(), &seq).ok());
  const TrackerConfig config = TrackerConfig::FromFile(kData + variant + ".yaml");
  RunOptions ro;
  ro.seed = 1;
  ro.progress = false;
  PipelineResult run;
  const Status s = RunOfflinePipeline(*seq, config, ro, &run);
  ASSERT_TRUE(s.ok()) << s.message();
  Trajectory recorded;
  ASSERT_TRUE(ReadTum(kData + variant + "_simu_office_planar_seed1.txt", &recorded).ok());
  const Trajectory& now = run.odometry.trajectory;
  ASSERT_EQ(now.size(), recorded.size()) << variant;
  const int64_t t_2s = seq->t_begin_ns() + SecToNs(2.0);
  size_t compared = 0;
  for (size_t i = 0; i < now.size() && recorded[i].t_ns <= t_2s; ++i, ++compared) {
    ASSERT_EQ(now[i].t_ns, recorded[i].t_ns) << variant << " pose " << i;
    const SE3 d = recorded[i].T_world_cam.inverse() * now[i].T_world_cam;
    ASSERT_LT(d.translation().norm(), 1e-6) << variant << " pose " << i;
    ASSERT_LT(RotationAngle(d.rotation()), 1e-6) << variant << " pose " << i;
  }
  EXPECT_GT(compared, 190u);
  TrajectoryErrors e_now, e_rec;
  ASSERT_TRUE(EvaluateTrajectory(*seq->groundtruth(), now, TrajectoryEvalOptions(), &e_now).ok());
  ASSERT_TRUE(EvaluateTrajectory(*seq->groundtruth(), recorded, TrajectoryEvalOptions(), &e_rec).ok());
  EXPECT_NEAR(e_now.ate_rmse_m, e_rec.ate_rmse_m, 0.02 * e_rec.ate_rmse_m) << variant;
}

TEST(Baseline, TsPosesAsRecordedBeforeTheRefactor) { CheckAgainstRecording("ts"); }
TEST(Baseline, TsemPosesAsRecordedBeforeTheRefactor) { CheckAgainstRecording("tsem4000"); }

}  // namespace
}  // namespace evtrack
