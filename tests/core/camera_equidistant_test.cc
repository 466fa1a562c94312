// The equidistant (Kannala-Brandt) model against OpenCV's cv::fisheye:
// projection, unprojection, and the rectification maps (mono and stereo).
#include <Eigen/Core>
#include <Eigen/Geometry>
// (Eigen before OpenCV's eigen.hpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <vector>

#include "core/camera.h"

namespace evtrack {
namespace {

// A wide lens (~150 deg diagonal) and an event camera of TUM-VIE's kind.
PinholeCamera Fisheye(int which) {
  PinholeCamera c;
  c.distortion = DistortionModel::kEquidistant;
  if (which == 0) {
    c.width = 640, c.height = 480;
    c.fx = 260, c.fy = 258, c.cx = 321.5, c.cy = 238.2;
    c.coeffs = {0.08, -0.04, 0.012, -0.002};
  } else {
    c.width = 1280, c.height = 720;
    c.fx = 1050.2, c.fy = 1049.8, c.cx = 634.1, c.cy = 362.7;
    c.coeffs = {-0.0465, 0.0186, -0.0272, 0.0168};
  }
  return c;
}

cv::Mat K(const PinholeCamera& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}
cv::Mat D(const PinholeCamera& c) {
  return (cv::Mat_<double>(1, 4) << c.coeffs[0], c.coeffs[1], c.coeffs[2], c.coeffs[3]);
}

std::vector<cv::Point2d> PixelGrid(const PinholeCamera& c) {
  std::vector<cv::Point2d> px;
  for (int y = 0; y < c.height; y += c.height / 12)
    for (int x = 0; x < c.width; x += c.width / 16) px.emplace_back(x + 0.25, y + 0.75);
  px.emplace_back(0, 0);
  px.emplace_back(c.width - 1, c.height - 1);
  return px;
}

TEST(EquidistantCamera, ProjectionAgreesWithFisheyeOverTheField) {
  for (int which : {0, 1}) {
    const PinholeCamera c = Fisheye(which);
    std::vector<cv::Point3d> pts;
    for (double ax = -1.2; ax <= 1.2; ax += 0.2)
      for (double ay = -1.0; ay <= 1.0; ay += 0.25) pts.emplace_back(std::tan(ax), std::tan(ay), 1.0);
    std::vector<cv::Point2d> out;
    cv::fisheye::projectPoints(pts, out, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K(c), D(c));
    for (size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector2d p = c.Project(Eigen::Vector3d(pts[i].x, pts[i].y, pts[i].z));
      EXPECT_NEAR(p.x(), out[i].x, 1e-8 * c.fx) << i;
      EXPECT_NEAR(p.y(), out[i].y, 1e-8 * c.fx) << i;
    }
  }
}

TEST(EquidistantCamera, UnprojectionAgreesWithFisheyeUndistortPoints) {
  for (int which : {0, 1}) {
    const PinholeCamera c = Fisheye(which);
    const std::vector<cv::Point2d> px = PixelGrid(c);
    std::vector<cv::Point2d> und;
    cv::fisheye::undistortPoints(
        px, und, K(c), D(c), cv::Mat(), cv::Mat(),
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-14));
    for (size_t i = 0; i < px.size(); ++i) {
      const Eigen::Vector3d ray = c.BackProject(Eigen::Vector2d(px[i].x, px[i].y), 1.0);
      EXPECT_NEAR(ray.x(), und[i].x, 1e-9 * std::max(1.0, std::abs(und[i].x))) << which << " px " << px[i];
      EXPECT_NEAR(ray.y(), und[i].y, 1e-9 * std::max(1.0, std::abs(und[i].y))) << which << " px " << px[i];
      // And back to the pixel.
      const Eigen::Vector2d back = c.Project(ray);
      EXPECT_NEAR(back.x(), px[i].x, 1e-7);
      EXPECT_NEAR(back.y(), px[i].y, 1e-7);
    }
  }
}

TEST(EquidistantCamera, OutsideTheImageCircleIsNaN) {
  PinholeCamera c = Fisheye(0);
  // theta_d = theta - 0.3 theta^3 never exceeds 0.70: theta_d = 1 has no theta.
  c.coeffs = {-0.3, 0, 0, 0};
  EXPECT_TRUE(std::isnan(c.Undistort(Eigen::Vector2d(1.0, 0.0)).x()));
  const Eigen::Vector2d xn = c.Undistort(Eigen::Vector2d(0.5, 0.0));
  EXPECT_NEAR(c.Distort(xn).x(), 0.5, 1e-12);
}

TEST(EquidistantCamera, MonocularRectificationMapsAgreeWithFisheye) {
  StereoRig rig;
  rig.left = Fisheye(1);
  rig.has_right = false;
  ASSERT_TRUE(rig.ComputeRectification().ok());
  const PinholeCamera& r = rig.rectified;
  cv::Mat P = (cv::Mat_<double>(3, 3) << r.fx, 0, r.cx, 0, r.fy, r.cy, 0, 0, 1);
  cv::Mat map1, map2;
  cv::fisheye::initUndistortRectifyMap(K(rig.left), D(rig.left), cv::Mat::eye(3, 3, CV_64F), P,
                                       cv::Size(r.width, r.height), CV_32FC1, map1, map2);
  // rectified -> raw: OpenCV's map (float32) against UnrectifyPixel.
  for (int y = 0; y < r.height; y += 37)
    for (int x = 0; x < r.width; x += 41) {
      const Eigen::Vector2d raw = rig.UnrectifyPixel(CameraSide::kLeft, Eigen::Vector2d(x, y));
      EXPECT_NEAR(raw.x(), map1.at<float>(y, x), 2e-3) << x << "," << y;
      EXPECT_NEAR(raw.y(), map2.at<float>(y, x), 2e-3) << x << "," << y;
    }
  // raw -> rectified: the LUT against undistortPoints with R = I, P.
  const std::vector<Eigen::Vector2f> lut = rig.RectificationLut(CameraSide::kLeft);
  const std::vector<cv::Point2d> px = PixelGrid(rig.left);
  std::vector<cv::Point2d> und;
  cv::fisheye::undistortPoints(px, und, K(rig.left), D(rig.left), cv::Mat::eye(3, 3, CV_64F), P,
                               cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-14));
  for (size_t i = 0; i < px.size(); ++i) {
    const Eigen::Vector2d e = rig.RectifyPixel(CameraSide::kLeft, Eigen::Vector2d(px[i].x, px[i].y));
    EXPECT_NEAR(e.x(), und[i].x, 1e-6) << px[i];
    EXPECT_NEAR(e.y(), und[i].y, 1e-6) << px[i];
    const int xi = static_cast<int>(px[i].x), yi = static_cast<int>(px[i].y);
    if (xi == px[i].x && yi == px[i].y && r.InImage(und[i].x, und[i].y)) {
      EXPECT_NEAR(lut[static_cast<size_t>(yi) * rig.left.width + xi].x(), und[i].x, 1e-3);
    }
  }
}

TEST(EquidistantCamera, StereoRectificationAgreesWithFisheye) {
  StereoRig rig;
  rig.left = Fisheye(1);
  rig.right = Fisheye(1);
  rig.right.cx += 3.0;
  rig.right.coeffs = {-0.041, 0.012, -0.020, 0.011};
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.02, Eigen::Vector3d(0.1, 1, 0.05).normalized()).toRotationMatrix();
  rig.T_right_left = SE3(R, Eigen::Vector3d(-0.12, 0.002, -0.001));
  ASSERT_TRUE(rig.ComputeRectification().ok());
  cv::Mat Rc, Tc, R1, R2, P1, P2, Q;
  cv::eigen2cv(R, Rc);
  cv::eigen2cv(Eigen::Vector3d(-0.12, 0.002, -0.001), Tc);
  const cv::Size size(rig.left.width, rig.left.height);
  cv::fisheye::stereoRectify(K(rig.left), D(rig.left), K(rig.right), D(rig.right), size, Rc, Tc, R1, R2, P1,
                             P2, Q, cv::CALIB_ZERO_DISPARITY, size, 0.0, 1.0);
  EXPECT_NEAR(rig.baseline_m, 0.12, 2e-3);
  for (int s = 0; s < 2; ++s) {
    const PinholeCamera& cam = s == 0 ? rig.left : rig.right;
    const std::vector<cv::Point2d> px = PixelGrid(cam);
    std::vector<cv::Point2d> und;
    cv::fisheye::undistortPoints(
        px, und, K(cam), D(cam), s == 0 ? R1 : R2, s == 0 ? P1 : P2,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-14));
    for (size_t i = 0; i < px.size(); ++i) {
      const Eigen::Vector2d e =
          rig.RectifyPixel(static_cast<CameraSide>(s), Eigen::Vector2d(px[i].x, px[i].y));
      EXPECT_NEAR(e.x(), und[i].x, 1e-6) << s << " " << px[i];
      EXPECT_NEAR(e.y(), und[i].y, 1e-6) << s << " " << px[i];
    }
  }
}

}  // namespace
}  // namespace evtrack
