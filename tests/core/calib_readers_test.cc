// Calibration readers (ESVO YAML, Kalibr camchain, DSEC cam_to_cam.yaml) and
// the shipped dataset configs: the published figures, the T_right_left
// convention checked against the published rectification, and bad files.
#include "core/io/calib_readers.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/io/dataset_config.h"

namespace evtrack {
namespace {

std::string TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + info->test_suite_name() + "_" + info->name() + "_" + name;
}
std::string Config(const std::string& name) {
  return std::string(EVTRACK_SOURCE_DIR) + "/configs/datasets/" + name + ".yaml";
}

// A rectified pair means R_rect_right * R_right_left * R_rect_left^T = I and
// R_rect_right * t_right_left = (-b, 0, 0): the published R, P and T agree.
void ExpectConsistentRectification(const StereoRig& rig, double rot_tol, double t_tol) {
  const Eigen::Matrix3d E = rig.R_rect_right * rig.T_right_left.rotation() * rig.R_rect_left.transpose();
  EXPECT_LT(RotationAngle(E), rot_tol);
  const Eigen::Vector3d t = rig.R_rect_right * rig.T_right_left.translation();
  EXPECT_NEAR(-t.x(), rig.baseline_m, t_tol);
  EXPECT_NEAR(t.y(), 0, t_tol);
  EXPECT_NEAR(t.z(), 0, t_tol);
}

TEST(CalibConfigs, RpgPublishedValues) {
  DatasetConfig c;
  const Status s = LoadDatasetConfig(Config("rpg"), &c);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(c.has_inline_calibration);
  const StereoRig& rig = c.inline_rig;
  EXPECT_EQ(rig.left.width, 240);
  EXPECT_EQ(rig.left.height, 180);
  EXPECT_EQ(rig.left.distortion, DistortionModel::kRadTan);
  EXPECT_DOUBLE_EQ(rig.rectified.fx, 156.925);
  EXPECT_NEAR(rig.baseline_m, 23.2327 / 156.925, 1e-12);
  EXPECT_NEAR(rig.baseline_m, 0.148, 1e-3);
  EXPECT_EQ(c.groundtruth_topic, "/optitrack/davis_stereo");
  ExpectConsistentRectification(rig, 2e-3, 2e-3);
}

TEST(CalibConfigs, UpennAndMvsecPublishedValues) {
  for (const char* name : {"upenn", "mvsec"}) {
    DatasetConfig c;
    const Status s = LoadDatasetConfig(Config(name), &c);
    ASSERT_TRUE(s.ok()) << s.message();
    const StereoRig& rig = c.inline_rig;
    EXPECT_EQ(rig.left.width, 346);
    EXPECT_EQ(rig.left.height, 260);
    EXPECT_EQ(rig.left.distortion, DistortionModel::kEquidistant);
    EXPECT_NEAR(rig.rectified.fx, 199.653, 1e-3);
    EXPECT_NEAR(rig.baseline_m, 0.1, 2e-3);
    ExpectConsistentRectification(rig, 1e-3, 1e-4);
  }
}

TEST(CalibConfigs, SimuAndDsec) {
  DatasetConfig c;
  ASSERT_TRUE(LoadDatasetConfig(Config("simu"), &c).ok());
  EXPECT_EQ(c.inline_rig.left.width, 346);
  EXPECT_EQ(c.inline_rig.rectified.cx, 173);
  EXPECT_EQ(c.inline_rig.rectified.cy, 130);
  EXPECT_EQ(c.inline_rig.rectified.fx, 200);
  EXPECT_NEAR(c.inline_rig.baseline_m, 0.15, 1e-15);
  EXPECT_EQ(c.inline_rig.left.distortion, DistortionModel::kNone);
  ExpectConsistentRectification(c.inline_rig, 1e-15, 1e-15);
  ASSERT_TRUE(LoadDatasetConfig(Config("dsec"), &c).ok());
  EXPECT_FALSE(c.has_inline_calibration);
  EXPECT_EQ(c.sensor_width, 640);
}

const char kCamchain[] =
    "cam0:\n"
    "  camera_model: pinhole\n"
    "  intrinsics: [226.38018519795807, 226.15002947047415, 173.6470807871759, 133.73271487507847]\n"
    "  distortion_model: equidistant\n"
    "  distortion_coeffs: [-0.048031442223833355, 0.011330957517194437, -0.055378166304281135, "
    "0.021500973881459395]\n"
    "  resolution: [346, 260]\n"
    "  rostopic: /davis/left/image_raw\n"
    "cam1:\n"
    "  T_cn_cnm1:\n"
    "  - [0.9999285439274112, 0.011088072985503046, -0.004467849222081981, -0.09988137641750752]\n"
    "  - [-0.011042817783611191, 0.9998887260774646, 0.01002953830336461, -0.0003927067773089277]\n"
    "  - [0.004578560319692358, -0.009979483987103495, 0.9999397215256256, 1.8880107752680777e-06]\n"
    "  - [0.0, 0.0, 0.0, 1.0]\n"
    "  camera_model: pinhole\n"
    "  intrinsics: [226.0181418548734, 225.7869434267677, 174.5433576736815, 124.21627572590607]\n"
    "  distortion_model: equidistant\n"
    "  distortion_coeffs: [-0.04846669832871334, 0.010092844338123635, -0.04293073765014637, "
    "0.005194706897326005]\n"
    "  resolution: [346, 260]\n";

TEST(CalibKalibr, CamchainWithComputedRectification) {
  const std::string p = TempPath("camchain.yaml");
  std::ofstream(p) << kCamchain;
  StereoRig rig;
  const Status s = ReadCalibrationFile(p, "", &rig);  // format detected
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(rig.left.distortion, DistortionModel::kEquidistant);
  EXPECT_DOUBLE_EQ(rig.right.cy, 124.21627572590607);
  EXPECT_NEAR(rig.T_right_left.translation().x(), -0.09988137641750752, 1e-15);
  // Rectification computed here: the baseline is |t| and R, T agree.
  EXPECT_NEAR(rig.baseline_m, rig.T_right_left.translation().norm(), 1e-9);
  ExpectConsistentRectification(rig, 1e-9, 1e-9);
}

TEST(CalibKalibr, BadFilesNameFileAndKey) {
  const std::string p = TempPath("bad.yaml");
  std::string text = kCamchain;
  text.replace(text.find("  intrinsics: [226.38018519795807, 226.15002947047415, "),
               std::string("  intrinsics: [226.38018519795807, 226.15002947047415, ").size(),
               "  intrinsics: [");
  std::ofstream(p) << text;
  StereoRig rig;
  Status s = ReadKalibrCamchain(p, &rig);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(p + ": key 'cam0.intrinsics': expected [fu, fv, pu, pv]"), std::string::npos)
      << s.message();
  std::ofstream(p)
      << "cam0: {intrinsics: [1, 1, 1, 1], resolution: [10, 10]}\ncam1: {intrinsics: [1, 1, 1, 1], "
         "resolution: [10, 10]}\n";
  s = ReadKalibrCamchain(p, &rig);
  EXPECT_NE(s.message().find("cam1.T_cn_cnm1' is missing"), std::string::npos) << s.message();
  std::ofstream(p) << "cam0: [unclosed\n";
  s = ReadCalibrationFile(p, "", &rig);
  EXPECT_NE(s.message().find(p + ": malformed YAML at line"), std::string::npos) << s.message();
  std::ofstream(p) << "foo: 1\n";
  s = ReadCalibrationFile(p, "", &rig);
  EXPECT_NE(s.message().find(p + ": unrecognised calibration file"), std::string::npos) << s.message();
}

TEST(CalibDsec, ComposesTheEventCameraExtrinsicsInOrder) {
  // Non-commuting rotations: T_30 = T_32 * T_21 * T_10 must be composed in this order.
  const SE3 T10(Eigen::Matrix3d(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY())),
                Eigen::Vector3d(-0.05, 0.001, 0));
  const SE3 T21(Eigen::Matrix3d(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX())),
                Eigen::Vector3d(-0.5, 0, 0.002));
  const SE3 T32(Eigen::Matrix3d(Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitZ())),
                Eigen::Vector3d(-0.05, 0, 0));
  auto rows = [](const SE3& T) {
    const Eigen::Matrix4d M = T.matrix();
    std::string s = "[";
    for (int r = 0; r < 4; ++r) {
      s += r ? ", [" : "[";
      for (int c = 0; c < 4; ++c) s += (c ? ", " : "") + std::to_string(M(r, c));
      s += "]";
    }
    return s + "]";
  };
  const std::string p = TempPath("cam_to_cam.yaml");
  std::ofstream(p)
      << "intrinsics:\n"
         "  cam0: {camera_matrix: [553.469, 553.399, 346.653, 216.521], distortion_coeffs: [-0.09, 0.19, "
         "0.0, 0.002], distortion_model: plumb_bob, resolution: [640, 480]}\n"
         "  cam3: {camera_matrix: [552.1, 551.4, 314.1, 240.6], distortion_coeffs: [-0.09, 0.2, 0.0, "
         "0.0], distortion_model: plumb_bob, resolution: [640, 480]}\n"
         "  camRect0: {camera_matrix: [534.094, 534.094, 335.446, 223.233], resolution: [640, 480]}\n"
         "extrinsics:\n"
      << "  T_10: " << rows(T10) << "\n  T_21: " << rows(T21) << "\n  T_32: " << rows(T32)
      << "\n  R_rect0: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n  R_rect3: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n";
  StereoRig rig;
  Status s = ReadCalibrationFile(p, "", &rig);
  ASSERT_TRUE(s.ok()) << s.message();
  const SE3 want = T32 * T21 * T10;
  EXPECT_LT((rig.T_right_left.matrix() - want.matrix()).norm(), 1e-5);
  EXPECT_NEAR(rig.baseline_m, -want.translation().x(), 1e-5);
  EXPECT_DOUBLE_EQ(rig.rectified.fx, 534.094);
  EXPECT_EQ(rig.left.distortion, DistortionModel::kRadTan);
  // Missing key.
  std::ofstream(p) << "intrinsics: {}\nextrinsics: {}\n";
  s = ReadDsecCamToCam(p, &rig);
  EXPECT_NE(s.message().find(p + ": key 'intrinsics.cam0' is missing"), std::string::npos) << s.message();
}

TEST(CalibEsvo, TwoFilesAndABadMatrix) {
  const std::string l = TempPath("left.yaml"), r = TempPath("right.yaml");
  const char* cam =
      "image_width: 240\nimage_height: 180\ncamera_matrix: {rows: 3, cols: 3, data: [196, 0, 105, 0, 196, "
      "72, 0, 0, "
      "1]}\ndistortion_model: plumb_bob\ndistortion_coefficients: {rows: 1, cols: 4, data: [-0.3, 0.1, 0, "
      "0]}\n"
      "rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n";
  std::ofstream(l)
      << cam << "projection_matrix: {rows: 3, cols: 4, data: [150, 0, 108, 0, 0, 150, 78, 0, 0, 0, 1, 0]}\n";
  std::ofstream(r)
      << cam
      << "projection_matrix: {rows: 3, cols: 4, data: [150, 0, 108, -15, 0, 150, 78, 0, 0, 0, 1, 0]}\n";
  StereoRig rig;
  Status s = ReadCalibrationFile(l, "esvo", &rig);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_NEAR(rig.baseline_m, 0.1, 1e-15);
  // No T_right_left in the files: derived from R and P.
  EXPECT_NEAR(rig.T_right_left.translation().x(), -0.1, 1e-15);
  std::ofstream(l) << cam << "projection_matrix: {rows: 3, cols: 4, data: [150, 0, 108]}\n";
  s = ReadEsvoCalib(l, r, &rig);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(l + ": key 'projection_matrix': expected 3x4 = 12 numbers, got 3"),
            std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace evtrack
