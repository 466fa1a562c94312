#pragma once
// Cameras and the stereo rig.
//
// PinholeCamera: intrinsics K = [fx 0 cx; 0 fy cy; 0 0 1] plus an optional
// distortion model applied to normalised coordinates:
//   radtan (plumb_bob, OpenCV): coeffs k1 k2 p1 p2 [k3]
//   equidistant (Kalibr / OpenCV fisheye): coeffs k1 k2 k3 k4
// Pixels: x = column, y = row; pixel centres at integer coordinates.
//
// StereoRig: raw left/right cameras, T_right_left (left -> right), and a
// rectification to a common distortion-free pinhole `rectified`:
//   p_rectL = R_rect_left * p_rawL, p_rectR = R_rect_right * p_rawR,
// the rectified right camera sits at x = +baseline in the rectified left
// frame, so a point at depth z has disparity x_left - x_right = f * b / z.
// The tracker works in the RECTIFIED LEFT frame; trajectories in files hold
// T_world_leftcam of the RAW left camera: T_world_raw = T_world_rect * T_rect_raw
// with T_rect_raw = (R_rect_left, 0) (identity for simulated, pre-rectified rigs).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/status.h"

namespace evtrack {

enum class DistortionModel { kNone, kRadTan, kEquidistant };
const char* DistortionModelName(DistortionModel m);
bool ParseDistortionModel(const std::string& name,
                          DistortionModel* m);  // none|radtan|plumb_bob|equidistant|fisheye

enum class CameraSide { kLeft = 0, kRight = 1 };

struct PinholeCamera {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  DistortionModel distortion = DistortionModel::kNone;
  std::vector<double> coeffs;

  Status Check() const;
  Eigen::Matrix3d K() const;

  // Normalised (z = 1) coordinates <-> distorted normalised coordinates.
  Eigen::Vector2d Distort(const Eigen::Vector2d& xn) const;
  // Inverse of Distort: radtan by Gauss-Newton (converges for the usual lens
  // ranges); equidistant by Newton on the incidence angle theta (NaN if no
  // theta in [0, pi/2) gives xd: a pixel outside the lens' image circle).
  Eigen::Vector2d Undistort(const Eigen::Vector2d& xd) const;

  // Camera-frame point -> pixel (distortion applied). z must be > 0.
  Eigen::Vector2d Project(const Eigen::Vector3d& p_cam) const;
  // Pixel -> point at depth z (distortion removed).
  Eigen::Vector3d BackProject(const Eigen::Vector2d& px, double depth) const;
  // Pixel -> point with inverse depth rho = 1/z.
  Eigen::Vector3d BackProjectInvDepth(const Eigen::Vector2d& px, double inv_depth) const {
    return BackProject(px, 1.0 / inv_depth);
  }
  bool InImage(double x, double y, double border = 0.0) const {
    return x >= border && y >= border && x <= width - 1 - border && y <= height - 1 - border;
  }
};

struct StereoRig {
  PinholeCamera left, right;  // raw cameras (events arrive in these pixels)
  SE3 T_right_left;           // raw left -> raw right
  Eigen::Matrix3d R_rect_left = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_rect_right = Eigen::Matrix3d::Identity();
  PinholeCamera rectified;        // common rectified pinhole (no distortion)
  double baseline_m = 0.0;        // rectified baseline
  bool has_right = true;          // false for monocular sources
  bool events_rectified = false;  // true: event pixels are already rectified

  // A rig that is rectified already (simulator): raw == rectified.
  static StereoRig Rectified(int width, int height, double f, double cx, double cy, double baseline_m);
  // Computes R_rect_*, `rectified` and baseline from left/right/T_right_left
  // (OpenCV stereoRectify, alpha = 0, same image size as the left camera).
  // A monocular rig gets the undistorted left pinhole.
  Status ComputeRectification();
  Status Check() const;

  const PinholeCamera& raw(CameraSide s) const { return s == CameraSide::kLeft ? left : right; }
  const Eigen::Matrix3d& R_rect(CameraSide s) const {
    return s == CameraSide::kLeft ? R_rect_left : R_rect_right;
  }
  SE3 T_rect_raw_left() const { return SE3(R_rect_left, Eigen::Vector3d::Zero()); }

  // Raw pixel of camera `side` -> rectified pixel (identity if events_rectified).
  Eigen::Vector2d RectifyPixel(CameraSide side, const Eigen::Vector2d& raw_px) const;
  // Rectified pixel -> raw pixel of camera `side`.
  Eigen::Vector2d UnrectifyPixel(CameraSide side, const Eigen::Vector2d& rect_px) const;
  // Lookup table over the raw image: entry (y * width + x) holds the
  // rectified (x, y) of raw pixel (x, y) as floats; NaN when it falls outside
  // the rectified image.
  std::vector<Eigen::Vector2f> RectificationLut(CameraSide side) const;
  // Validity mask over the rectified image: 1 where the rectified pixel maps
  // back inside the raw left image.
  std::vector<uint8_t> RectifiedValidMask() const;
};

}  // namespace evtrack
