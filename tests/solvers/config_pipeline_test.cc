#include <gtest/gtest.h>

#include <fstream>

#include "solvers/frame_record.h"
#include "solvers/tracker_config.h"

namespace evtrack {
namespace {

const std::string kDir = std::string(EVTRACK_SOURCE_DIR) + "/configs/trackers/";

TEST(TrackerConfig, TheSixVariantsLoadAndSaySoExplicitly) {
  struct V {
    const char* file;
    const char* policy;
    int em_events;
  };
  const StereoRig rig = StereoRig::Rectified(346, 260, 200, 173, 130, 0.15);
  for (const V& v : {V{"ts", "ts", 4000}, V{"em2000", "em", 2000}, V{"em3000", "em", 3000},
                     V{"em4000", "em", 4000}, V{"em5000", "em", 5000}, V{"tsem4000", "tsem", 4000}}) {
    const TrackerConfig c = TrackerConfig::FromFile(kDir + v.file + ".yaml");
    EXPECT_EQ(c.name, v.file);
    EXPECT_EQ(c.policy_name, v.policy);
    EXPECT_EQ(c.em_node["num_events"].as<int>(), v.em_events) << v.file;
    EXPECT_EQ(c.tracker.max_points, 2000);
    EXPECT_EQ(c.tracker.max_iterations, 10);
    EXPECT_EQ(c.tracker.loss, "huber");
    EXPECT_EQ(c.tracker.loss_scale, 50.0);
    EXPECT_EQ(c.pipeline.tracking_rate_hz, 100.0);
    EXPECT_EQ(c.pipeline.map, "auto");
    EXPECT_EQ(c.pipeline.reinit, "auto");
    EXPECT_EQ(c.estimator_name, "per_frame");
    EXPECT_EQ(c.ts_node["decay_s"].as<double>(), 0.03);
    // Every key of every block is explicit in the file.
    const YAML::Node eff = c.ToYaml();
    const YAML::Node file = YAML::LoadFile(kDir + v.file + ".yaml");
    EXPECT_EQ(eff["gt_map"]["rate_hz"].as<double>(), 20.0);
    for (const char* block : {"tracker", "degeneracy", "pipeline", "gt_map", "estimator"})
      for (const auto& kv : eff[block])
        EXPECT_TRUE(file[block][kv.first.as<std::string>()].IsDefined())
            << v.file << ": " << block << "." << kv.first.as<std::string>() << " not explicit";
    for (const auto& kv : eff["policy"])
      EXPECT_TRUE(file["policy"][kv.first.as<std::string>()].IsDefined()) << v.file;
    EXPECT_NO_THROW(c.ValidateRepresentations(rig)) << v.file;
    auto p = c.CreatePolicy();
    EXPECT_EQ(p->name(), v.policy);
    EXPECT_EQ(p->lambda_mode(), LambdaMode::kEsvo);
  }
  const TrackerConfig t = TrackerConfig::FromFile(kDir + "tsem4000.yaml");
  auto p = t.CreatePolicy();
  EXPECT_EQ(dynamic_cast<TsEmThresholdPolicy*>(p.get())->lambda_threshold(), 31.0);
}

TEST(TrackerConfig, UnknownKeysAndBadValuesNameFileAndKey) {
  struct Case {
    const char* yaml;
    const char* key;
  };
  for (const Case& c :
       {Case{"tracker:\n  max_iteration: 3\n", "tracker.max_iteration"},
        Case{"trackr:\n  max_iterations: 3\n", "trackr"},
        Case{"tracker:\n  max_points: -5\n", "tracker.max_points"},
        Case{"policy:\n  name: tsem\n  lambda_treshold: 3\n", "policy.lambda_treshold"},
        Case{"policy:\n  name: hybrid\n", "policy.name"},
        Case{"gt_map:\n  min_points: 0\n", "key 'gt_map.min_points': must be >= 1"},
        Case{"gt_map:\n  min_point: 10\n", "key 'gt_map.min_point': is not a known key"},
        Case{"tracker:\n  max_points: 50\n  min_valid_points: 100\n",
             "key 'tracker.min_valid_points': must be <= tracker.max_points"},
        Case{"tracker:\n  motion_model: kalman\n", "key 'tracker.motion_model': unknown"},
        Case{"estimator:\n  name: kalman\n", "key 'estimator.name': unknown estimator"},
        Case{"estimator:\n  window: 3\n", "key 'estimator.window': is not a known key"},
        Case{"pipeline:\n  reinit: never\n", "key 'pipeline.reinit': must be auto, gt or map"},
        Case{"pipeline:\n  map: lidar\n", "key 'pipeline.map': unknown map source 'lidar'"},
        Case{"pipeline:\n  tracking_rate_hz: -100\n", "pipeline.tracking_rate_hz"},
        Case{"representations:\n  tss: {}\n", "representations.tss"}}) {
    try {
      TrackerConfig::FromString(c.yaml, "my_tracker.yaml");
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const Error& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find("my_tracker.yaml"), std::string::npos) << w;
      EXPECT_NE(w.find(c.key), std::string::npos) << "expected key " << c.key << " in: " << w;
    }
  }
  // Representation blocks are checked against a rig, keys named in full.
  for (const Case& c :
       {Case{"representations:\n  em:\n    num_event: 10\n", "representations.em.num_event"},
        Case{"representations:\n  em:\n    profile: sloped\n", "representations.em.profile"},
        Case{"representations:\n  em:\n    profile: flat\n    lag_compensation: offset_free\n",
             "representations.em.lag_compensation"}}) {
    const TrackerConfig t = TrackerConfig::FromString(c.yaml, "my_tracker.yaml");
    try {
      t.ValidateRepresentations(StereoRig::Rectified(346, 260, 200, 173, 130, 0.15));
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("my_tracker.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST(FrameRecord, CsvHasOneColumnPerFieldAndAHeader) {
  std::ostringstream s;
  WriteFrameCsvHeader(s);
  FrameRecord r;
  r.t_ns = 1500000001;
  r.representation = "em";
  r.lambda = 12.5;
  r.lost = true;
  r.lost_reason = "too few, really";
  WriteFrameCsvRow(r, s);
  std::istringstream in(s.str());
  std::string h, row;
  std::getline(in, h);
  std::getline(in, row);
  const long columns = static_cast<long>(FrameCsvColumns().size());
  EXPECT_EQ(columns, 30);
  EXPECT_EQ(std::count(h.begin(), h.end(), ','), columns - 1);
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), columns - 1);
  EXPECT_EQ(row.substr(0, 15), "1.500000001,em,");
  EXPECT_NE(row.find("too few; really"), std::string::npos);
}

// One schema: what the writer writes the reader reads back, by name, and a
// missing column or a malformed cell is an error naming it.
TEST(FrameRecord, CsvRoundTripAndMissingColumnsAreErrors) {
  FrameRecord r;
  r.t_ns = 1600000000123456789;
  r.stamp_ns = r.t_ns - 5;
  r.representation = "ts";
  r.lambda_mode = "esvo";
  r.lambda = 31.5;
  r.iterations = 7;
  r.points_map = 4321;
  r.map_updated = true;
  r.map_ms = 1.25;
  r.termination = "CONVERGENCE";
  r.T_world_cam =
      SE3(Eigen::Quaterniond(0.9, 0.1, -0.2, 0.3).normalized(), Eigen::Vector3d(1.5, -2.25, 0.125));
  const std::string dir = ::testing::TempDir();
  {
    std::ofstream f(dir + "/frames_rt.csv");
    WriteFrameCsvHeader(f);
    WriteFrameCsvRow(r, f);
  }
  std::vector<FrameRecord> back;
  ASSERT_TRUE(ReadFramesCsv(dir + "/frames_rt.csv", &back).ok());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].t_ns, r.t_ns);
  EXPECT_EQ(back[0].stamp_ns, r.stamp_ns);
  EXPECT_EQ(back[0].iterations, 7);
  EXPECT_EQ(back[0].points_map, 4321);
  EXPECT_TRUE(back[0].map_updated);
  EXPECT_EQ(back[0].lambda, 31.5);
  EXPECT_LT((back[0].T_world_cam.translation() - r.T_world_cam.translation()).norm(), 1e-9);
  EXPECT_LT(back[0].T_world_cam.quaternion().angularDistance(r.T_world_cam.quaternion()), 1e-8);
  // Drop a column from the header and the row.
  {
    std::ofstream f(dir + "/frames_missing.csv");
    f << "t,representation\n1.0,ts\n";
  }
  const Status s = ReadFramesCsv(dir + "/frames_missing.csv", &back);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("column 'lambda_mode' is missing"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace evtrack
