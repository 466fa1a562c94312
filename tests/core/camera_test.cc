#include "core/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <vector>

namespace evtrack {

PinholeCamera Davis346(DistortionModel m) {
  PinholeCamera c;
  c.width = 346;
  c.height = 260;
  c.fx = 226.38;
  c.fy = 226.15;
  c.cx = 173.6;
  c.cy = 133.7;
  c.distortion = m;
  if (m == DistortionModel::kRadTan) c.coeffs = {-0.048, 0.079, -0.0003, 0.0004};
  if (m == DistortionModel::kEquidistant) c.coeffs = {-0.048, 0.009, -0.023, 0.007};
  return c;
}

TEST(Camera, ProjectBackProjectRoundTrip) {
  for (auto m : {DistortionModel::kNone, DistortionModel::kRadTan, DistortionModel::kEquidistant}) {
    const PinholeCamera c = Davis346(m);
    for (double x : {5.0, 100.0, 173.0, 300.0})
      for (double y : {5.0, 130.0, 250.0}) {
        const Eigen::Vector3d p = c.BackProject(Eigen::Vector2d(x, y), 2.5);
        EXPECT_NEAR(p.z(), 2.5, 1e-12);
        const Eigen::Vector2d back = c.Project(p);
        EXPECT_NEAR(back.x(), x, 1e-6) << DistortionModelName(m);
        EXPECT_NEAR(back.y(), y, 1e-6);
        const Eigen::Vector3d q = c.BackProjectInvDepth(Eigen::Vector2d(x, y), 0.4);
        EXPECT_NEAR(q.z(), 2.5, 1e-12);
      }
  }
}

TEST(Camera, RadTanAgreesWithOpenCV) {
  const PinholeCamera c = Davis346(DistortionModel::kRadTan);
  std::vector<cv::Point3d> pts = {{0.1, 0.2, 1.0}, {-0.5, 0.3, 2.0}, {0.4, -0.4, 1.5}};
  cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  cv::Mat d = (cv::Mat_<double>(1, 4) << c.coeffs[0], c.coeffs[1], c.coeffs[2], c.coeffs[3]);
  std::vector<cv::Point2d> out;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, d, out);
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d p = c.Project(Eigen::Vector3d(pts[i].x, pts[i].y, pts[i].z));
    EXPECT_NEAR(p.x(), out[i].x, 1e-9);
    EXPECT_NEAR(p.y(), out[i].y, 1e-9);
  }
}

TEST(Camera, EquidistantAgreesWithOpenCVFisheye) {
  const PinholeCamera c = Davis346(DistortionModel::kEquidistant);
  std::vector<cv::Point3d> pts = {{0.1, 0.2, 1.0}, {-0.5, 0.3, 2.0}, {0.4, -0.4, 1.5}};
  cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  cv::Mat d = (cv::Mat_<double>(1, 4) << c.coeffs[0], c.coeffs[1], c.coeffs[2], c.coeffs[3]);
  std::vector<cv::Point2d> out;
  cv::fisheye::projectPoints(pts, out, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, d);
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d p = c.Project(Eigen::Vector3d(pts[i].x, pts[i].y, pts[i].z));
    EXPECT_NEAR(p.x(), out[i].x, 1e-9);
    EXPECT_NEAR(p.y(), out[i].y, 1e-9);
  }
}

TEST(StereoRig, RectifiedRigHasExpectedDisparity) {
  const StereoRig rig = StereoRig::Rectified(346, 260, 200, 173, 130, 0.15);
  ASSERT_TRUE(rig.Check().ok());
  const Eigen::Vector3d pL(0.2, -0.1, 2.0);
  const Eigen::Vector3d pR = rig.T_right_left * pL;
  const double disparity = rig.left.Project(pL).x() - rig.right.Project(pR).x();
  EXPECT_NEAR(disparity, 200 * 0.15 / 2.0, 1e-12);
}

TEST(StereoRig, ComputedRectificationAlignsRows) {
  StereoRig rig;
  rig.left = Davis346(DistortionModel::kRadTan);
  rig.right = Davis346(DistortionModel::kRadTan);
  rig.right.cx = 170.1;
  rig.T_right_left = SE3(ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.005)), Eigen::Vector3d(-0.1, 0.002, 0.001));
  ASSERT_TRUE(rig.ComputeRectification().ok());
  EXPECT_NEAR(rig.baseline_m, 0.1, 0.002);
  // A 3D point: its rectified projections in both cameras share a row, and
  // the disparity is f b / z_rect.
  const Eigen::Vector3d pL(0.3, 0.2, 3.0);
  const Eigen::Vector2d rawL = rig.left.Project(pL);
  const Eigen::Vector2d rawR = rig.right.Project(rig.T_right_left * pL);
  const Eigen::Vector2d rL = rig.RectifyPixel(CameraSide::kLeft, rawL);
  const Eigen::Vector2d rR = rig.RectifyPixel(CameraSide::kRight, rawR);
  EXPECT_NEAR(rL.y(), rR.y(), 1e-6);
  const double z_rect = (rig.R_rect_left * pL).z();
  EXPECT_NEAR(rL.x() - rR.x(), rig.rectified.fx * rig.baseline_m / z_rect, 1e-6);
  // Rectify then unrectify returns the raw pixel.
  const Eigen::Vector2d back = rig.UnrectifyPixel(CameraSide::kLeft, rL);
  EXPECT_NEAR(back.x(), rawL.x(), 1e-6);
  EXPECT_NEAR(back.y(), rawL.y(), 1e-6);
  // The lookup table agrees with RectifyPixel.
  const auto lut = rig.RectificationLut(CameraSide::kLeft);
  const Eigen::Vector2d r = rig.RectifyPixel(CameraSide::kLeft, Eigen::Vector2d(100, 50));
  EXPECT_NEAR(lut[50 * 346 + 100].x(), r.x(), 1e-4);
  EXPECT_NEAR(lut[50 * 346 + 100].y(), r.y(), 1e-4);
}

TEST(Camera, CheckRejectsBadIntrinsics) {
  PinholeCamera c = Davis346(DistortionModel::kRadTan);
  c.coeffs = {1, 2};
  EXPECT_FALSE(c.Check().ok());
  c = Davis346(DistortionModel::kNone);
  c.fx = -1;
  EXPECT_FALSE(c.Check().ok());
}

}  // namespace evtrack
