#include "core/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace evtrack {

const char* DistortionModelName(DistortionModel m) {
  switch (m) {
    case DistortionModel::kNone:
      return "none";
    case DistortionModel::kRadTan:
      return "radtan";
    case DistortionModel::kEquidistant:
      return "equidistant";
  }
  return "?";
}

bool ParseDistortionModel(const std::string& name, DistortionModel* m) {
  if (name == "none" || name.empty())
    *m = DistortionModel::kNone;
  else if (name == "radtan" || name == "plumb_bob" || name == "radial-tangential")
    *m = DistortionModel::kRadTan;
  else if (name == "equidistant" || name == "fisheye" || name == "kannala_brandt")
    *m = DistortionModel::kEquidistant;
  else
    return false;
  return true;
}

Status PinholeCamera::Check() const {
  if (width <= 0 || height <= 0) return Status::Error("camera resolution must be positive");
  if (!(fx > 0) || !(fy > 0)) return Status::Error("camera focal lengths must be positive");
  if (!std::isfinite(cx) || !std::isfinite(cy)) return Status::Error("camera principal point is not finite");
  if (distortion == DistortionModel::kRadTan && coeffs.size() != 4 && coeffs.size() != 5)
    return Status::Error("radtan distortion needs 4 or 5 coefficients (k1 k2 p1 p2 [k3])");
  if (distortion == DistortionModel::kEquidistant && coeffs.size() != 4)
    return Status::Error("equidistant distortion needs 4 coefficients (k1 k2 k3 k4)");
  return Status::Ok();
}

Eigen::Matrix3d PinholeCamera::K() const {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

Eigen::Vector2d PinholeCamera::Distort(const Eigen::Vector2d& xn) const {
  const double x = xn.x(), y = xn.y();
  switch (distortion) {
    case DistortionModel::kNone:
      return xn;
    case DistortionModel::kRadTan: {
      const double k1 = coeffs[0], k2 = coeffs[1], p1 = coeffs[2], p2 = coeffs[3];
      const double k3 = coeffs.size() > 4 ? coeffs[4] : 0.0;
      const double r2 = x * x + y * y;
      const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
      return Eigen::Vector2d(x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
                             y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y);
    }
    case DistortionModel::kEquidistant: {
      const double r = std::sqrt(x * x + y * y);
      if (r < 1e-12) return xn;
      const double th = std::atan(r);
      const double th2 = th * th;
      const double thd =
          th * (1 + th2 * (coeffs[0] + th2 * (coeffs[1] + th2 * (coeffs[2] + th2 * coeffs[3]))));
      return xn * (thd / r);
    }
  }
  return xn;
}

Eigen::Vector2d PinholeCamera::Undistort(const Eigen::Vector2d& xd) const {
  if (distortion == DistortionModel::kNone) return xd;
  if (distortion == DistortionModel::kEquidistant) {
    // Kannala-Brandt: theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8) is
    // radial only: Newton on theta, then x_n = x_d tan(theta) / theta_d.
    const double thd = std::min(xd.norm(), M_PI / 2);
    if (thd < 1e-12) return xd;
    const double k1 = coeffs[0], k2 = coeffs[1], k3 = coeffs[2], k4 = coeffs[3];
    double th = thd;
    for (int it = 0; it < 50; ++it) {
      const double t2 = th * th;
      const double f = th * (1 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4)))) - thd;
      const double df = 1 + t2 * (3 * k1 + t2 * (5 * k2 + t2 * (7 * k3 + t2 * 9 * k4)));
      const double step = f / df;
      th -= step;
      if (std::abs(step) < 1e-15) break;
    }
    const double t2 = th * th;
    const double residual = th * (1 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4)))) - thd;
    if (!(th >= 0 && th < M_PI / 2) || !(std::abs(residual) < 1e-9))
      return Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::quiet_NaN());
    return xd.normalized() * std::tan(th);
  }
  // Gauss-Newton on Distort(xn) = xd with a numeric Jacobian.
  Eigen::Vector2d xn = xd;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d f = Distort(xn) - xd;
    if (f.squaredNorm() < 1e-24) break;
    const double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (Distort(xn + Eigen::Vector2d(h, 0)) - Distort(xn - Eigen::Vector2d(h, 0))) / (2 * h);
    J.col(1) = (Distort(xn + Eigen::Vector2d(0, h)) - Distort(xn - Eigen::Vector2d(0, h))) / (2 * h);
    xn -= J.inverse() * f;
  }
  return xn;
}

Eigen::Vector2d PinholeCamera::Project(const Eigen::Vector3d& p_cam) const {
  const Eigen::Vector2d xd = Distort(Eigen::Vector2d(p_cam.x() / p_cam.z(), p_cam.y() / p_cam.z()));
  return Eigen::Vector2d(fx * xd.x() + cx, fy * xd.y() + cy);
}

Eigen::Vector3d PinholeCamera::BackProject(const Eigen::Vector2d& px, double depth) const {
  const Eigen::Vector2d xn = Undistort(Eigen::Vector2d((px.x() - cx) / fx, (px.y() - cy) / fy));
  return Eigen::Vector3d(xn.x() * depth, xn.y() * depth, depth);
}

StereoRig StereoRig::Rectified(int width, int height, double f, double cx, double cy, double baseline_m) {
  StereoRig rig;
  PinholeCamera cam;
  cam.width = width;
  cam.height = height;
  cam.fx = cam.fy = f;
  cam.cx = cx;
  cam.cy = cy;
  rig.left = rig.right = rig.rectified = cam;
  rig.T_right_left = SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-baseline_m, 0, 0));
  rig.baseline_m = baseline_m;
  rig.events_rectified = true;
  return rig;
}

Status StereoRig::ComputeRectification() {
  EVTRACK_RETURN_IF_ERROR(left.Check());
  if (!has_right) {
    R_rect_left = Eigen::Matrix3d::Identity();
    rectified = left;
    rectified.distortion = DistortionModel::kNone;
    rectified.coeffs.clear();
    baseline_m = 0;
    return Status::Ok();
  }
  EVTRACK_RETURN_IF_ERROR(right.Check());
  // OpenCV asserts (throws) on these; a calibration file can hold them.
  if (!T_right_left.matrix().allFinite())
    return Status::Error("stereo rig: T_right_left has non-finite entries");
  if (!(T_right_left.translation().norm() > 0))
    return Status::Error("stereo rig: T_right_left has no translation (the cameras coincide: no baseline)");
  cv::Mat K1, K2, R, T;
  cv::eigen2cv(left.K(), K1);
  cv::eigen2cv(right.K(), K2);
  cv::eigen2cv(T_right_left.rotation(), R);
  cv::eigen2cv(Eigen::Vector3d(T_right_left.translation()), T);
  cv::Mat R1, R2, P1, P2, Q;
  const cv::Size size(left.width, left.height);
  const bool fisheye = left.distortion == DistortionModel::kEquidistant;
  auto dist = [](const PinholeCamera& c) {
    cv::Mat d(1, static_cast<int>(c.coeffs.size()), CV_64F);
    for (size_t i = 0; i < c.coeffs.size(); ++i) d.at<double>(0, static_cast<int>(i)) = c.coeffs[i];
    if (c.coeffs.empty()) d = cv::Mat::zeros(1, 4, CV_64F);
    return d;
  };
  try {
    if (fisheye) {
      cv::fisheye::stereoRectify(K1, dist(left), K2, dist(right), size, R, T, R1, R2, P1, P2, Q,
                                 cv::CALIB_ZERO_DISPARITY, size, 0.0, 1.0);
    } else {
      cv::stereoRectify(K1, dist(left), K2, dist(right), size, R, T, R1, R2, P1, P2, Q,
                        cv::CALIB_ZERO_DISPARITY, 0.0, size);
    }
  } catch (const cv::Exception& e) {
    return Status::Error(std::string("stereo rectification failed: ") + e.what());
  }
  cv::cv2eigen(R1, R_rect_left);
  cv::cv2eigen(R2, R_rect_right);
  rectified = PinholeCamera();
  rectified.width = left.width;
  rectified.height = left.height;
  rectified.fx = P1.at<double>(0, 0);
  rectified.fy = P1.at<double>(1, 1);
  rectified.cx = P1.at<double>(0, 2);
  rectified.cy = P1.at<double>(1, 2);
  baseline_m = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  if (baseline_m < 0)
    return Status::Error("stereo rectification gave a negative baseline: is T_right_left inverted?");
  events_rectified = false;
  return Status::Ok();
}

Status StereoRig::Check() const {
  EVTRACK_RETURN_IF_ERROR(left.Check());
  if (has_right) EVTRACK_RETURN_IF_ERROR(right.Check());
  EVTRACK_RETURN_IF_ERROR(rectified.Check());
  if (has_right && !(baseline_m > 0)) return Status::Error("stereo baseline must be positive");
  return Status::Ok();
}

Eigen::Vector2d StereoRig::RectifyPixel(CameraSide side, const Eigen::Vector2d& raw_px) const {
  if (events_rectified) return raw_px;
  const PinholeCamera& cam = raw(side);
  const Eigen::Vector3d ray = cam.BackProject(raw_px, 1.0);
  const Eigen::Vector3d r = R_rect(side) * ray;
  return Eigen::Vector2d(rectified.fx * r.x() / r.z() + rectified.cx,
                         rectified.fy * r.y() / r.z() + rectified.cy);
}

Eigen::Vector2d StereoRig::UnrectifyPixel(CameraSide side, const Eigen::Vector2d& rect_px) const {
  if (events_rectified) return rect_px;
  const Eigen::Vector3d r((rect_px.x() - rectified.cx) / rectified.fx,
                          (rect_px.y() - rectified.cy) / rectified.fy, 1.0);
  return raw(side).Project(R_rect(side).transpose() * r);
}

std::vector<Eigen::Vector2f> StereoRig::RectificationLut(CameraSide side) const {
  const PinholeCamera& cam = raw(side);
  std::vector<Eigen::Vector2f> lut(static_cast<size_t>(cam.width) * cam.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector2d r = RectifyPixel(side, Eigen::Vector2d(x, y));
      Eigen::Vector2f& out = lut[static_cast<size_t>(y) * cam.width + x];
      if (std::isfinite(r.x()) && std::isfinite(r.y()) && rectified.InImage(r.x(), r.y()))
        out = r.cast<float>();
      else
        out = Eigen::Vector2f(nan, nan);
    }
  }
  return lut;
}

std::vector<uint8_t> StereoRig::RectifiedValidMask() const {
  std::vector<uint8_t> mask(static_cast<size_t>(rectified.width) * rectified.height, 1);
  if (events_rectified) return mask;
  for (int y = 0; y < rectified.height; ++y)
    for (int x = 0; x < rectified.width; ++x) {
      const Eigen::Vector2d p = UnrectifyPixel(CameraSide::kLeft, Eigen::Vector2d(x, y));
      mask[static_cast<size_t>(y) * rectified.width + x] =
          std::isfinite(p.x()) && left.InImage(p.x(), p.y()) ? 1 : 0;
    }
  return mask;
}

}  // namespace evtrack
