#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "core/config.h"
#include "core/io/tum.h"
#include "core/map.h"
#include "core/trajectory.h"

namespace evtrack {

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(Trajectory, InterpolatesSlerpAndLinear) {
  Trajectory t;
  t.Append(0, SE3::Identity());
  t.Append(1000, SE3(ExpSO3(Eigen::Vector3d(0, 0.8, 0)), Eigen::Vector3d(1, 0, 0)));
  SE3 T;
  ASSERT_TRUE(t.Interpolate(250, &T));
  EXPECT_NEAR(T.translation().x(), 0.25, 1e-12);
  EXPECT_NEAR(RotationAngle(T.rotation()), 0.2, 1e-12);
  EXPECT_FALSE(t.Interpolate(-1, &T));
  EXPECT_FALSE(t.Interpolate(1001, &T));
  EXPECT_NEAR(t.PathLengthM(), 1.0, 1e-12);
  EXPECT_NEAR(t.DurationSec(), 1e-6, 1e-18);
}

TEST(TumIo, RoundTripKeepsNanoseconds) {
  Trajectory t;
  t.Append(1600000000123456789LL, SE3(ExpSO3(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(1, 2, 3)));
  t.Append(1600000000123456790LL, SE3::Identity());
  const std::string path = TempPath("tum_roundtrip.txt");
  ASSERT_TRUE(WriteTum(path, t).ok());
  Trajectory back;
  ASSERT_TRUE(ReadTum(path, &back).ok());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].t_ns, 1600000000123456789LL);
  EXPECT_EQ(back[1].t_ns, 1600000000123456790LL);
  EXPECT_LT((back[0].T_world_cam.matrix() - t[0].T_world_cam.matrix()).norm(), 1e-8);
  EXPECT_TRUE(LooksLikeTum(path));
}

TEST(TumIo, BadLineIsNamed) {
  const std::string path = TempPath("tum_bad.txt");
  {
    std::ofstream f(path);
    f << "# comment\n0.0 0 0 0 0 0 0 1\n0.1 0 0 0 0 0 1\n";
  }
  Trajectory t;
  const Status s = ReadTum(path, &t);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path + ":3:"), std::string::npos) << s.message();
  {
    std::ofstream f(path);
    f << "0.2 0 0 0 0 0 0 1\n0.1 0 0 0 0 0 0 1\n";
  }
  const Status s2 = ReadTum(path, &t);
  ASSERT_FALSE(s2.ok());
  EXPECT_NE(s2.message().find("does not increase"), std::string::npos);
  EXPECT_FALSE(ReadTum(TempPath("missing.txt"), &t).ok());
}

struct DemoOptions {
  double decay_s = 0.03;
  int max_iterations = 10;
  std::string loss = "huber";
  std::vector<double> values;
  bool Check(std::string* why) const {
    if (decay_s <= 0) {
      *why = "key 'decay_s': must be > 0";
      return false;
    }
    return true;
  }
};

TEST(Config, ReadsKeysKeepsDefaultsAndNamesErrors) {
  YamlReader r =
      YamlReader::FromString("decay_s: 0.05\nsolver:\n  max_iterations: 7\nvalues: [1, 2.5]\n", "demo.yaml");
  DemoOptions o;
  r.Get("decay_s", &o.decay_s);
  r.Get("loss", &o.loss);
  r.Get("values", &o.values);
  YamlReader solver = r.Child("solver");
  solver.Get("max_iterations", &o.max_iterations);
  solver.Finish();
  r.Finish();
  EXPECT_DOUBLE_EQ(o.decay_s, 0.05);
  EXPECT_EQ(o.loss, "huber");
  EXPECT_EQ(o.max_iterations, 7);
  ASSERT_EQ(o.values.size(), 2u);

  YamlReader bad = YamlReader::FromString("solver:\n  max_iterations: ten\n", "bad.yaml");
  YamlReader bs = bad.Child("solver");
  try {
    bs.Get("max_iterations", &o.max_iterations);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml: key 'solver.max_iterations'"), std::string::npos)
        << e.what();
  }
  YamlReader unknown = YamlReader::FromString("decay: 1\n", "u.yaml");
  unknown.Get("decay_s", &o.decay_s);
  try {
    unknown.Finish();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'decay'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(YamlReader::FromString("a: [1, 2\n", "m.yaml"), Error);
  EXPECT_THROW(YamlReader::FromFile("/nonexistent/x.yaml"), Error);
  o.decay_s = -1;
  EXPECT_THROW(CheckOrThrow(o, "demo.yaml"), Error);
}

TEST(SemiDenseMap, WritesPly) {
  SemiDenseMap m;
  m.points.push_back({Eigen::Vector3d(1, 2, 3), 0.5, 0.01});
  const std::string path = TempPath("map.ply");
  ASSERT_TRUE(WritePly(m, path).ok());
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "ply");
}

}  // namespace evtrack
