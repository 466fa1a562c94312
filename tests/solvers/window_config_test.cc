// configs/trackers/*_window.yaml are their per-frame variant plus the
// estimator block: every other key equal (kept in step), and the block reads.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "solvers/tracker_config.h"

namespace evtrack {
namespace {

const std::string kDir = std::string(EVTRACK_SOURCE_DIR) + "/configs/trackers/";

TEST(WindowConfigs, EqualTheirPerFrameVariantButForTheEstimator) {
  for (const char* base : {"ts", "tsem4000"}) {
    SCOPED_TRACE(base);
    YAML::Node a = YAML::LoadFile(kDir + base + ".yaml");
    YAML::Node b = YAML::LoadFile(kDir + base + "_window.yaml");
    EXPECT_EQ(b["name"].as<std::string>(), std::string(base) + "_window");
    EXPECT_EQ(a["estimator"]["name"].as<std::string>(), "per_frame");
    for (YAML::Node* n : {&a, &b}) {
      n->remove("name");
      n->remove("estimator");
    }
    EXPECT_EQ(ToYamlString(a), ToYamlString(b));
    // The effective configurations agree too, but for the estimator.
    const TrackerConfig ca = TrackerConfig::FromFile(kDir + base + ".yaml");
    const TrackerConfig cb = TrackerConfig::FromFile(kDir + base + "_window.yaml");
    YAML::Node ya = ca.ToYaml(), yb = cb.ToYaml();
    EXPECT_EQ(cb.estimator_name, "sliding_window");
    EXPECT_EQ(yb["estimator"]["window"].as<int>(), 5);
    EXPECT_GT(yb["estimator"]["motion_prior_weight"].as<double>(), 0.0);
    for (YAML::Node* n : {&ya, &yb}) {
      n->remove("name");
      n->remove("estimator");
    }
    EXPECT_EQ(ToYamlString(ya), ToYamlString(yb));
  }
}

}  // namespace
}  // namespace evtrack
