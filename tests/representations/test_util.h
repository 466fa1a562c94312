#pragma once
// Helpers shared by the representations tests.
#include <cmath>

#include "core/camera.h"
#include "core/events.h"
#include "core/geometry.h"

namespace evtrack {
namespace test {

// A small pre-rectified rig (raw == rectified).
inline StereoRig SmallRig(int w = 40, int h = 30) {
  return StereoRig::Rectified(w, h, 30.0, w / 2.0, h / 2.0, 0.1);
}

// A DAVIS346-like stereo rig with radtan distortion, rectified by OpenCV.
inline StereoRig DistortedRig() {
  auto cam = [](double cx) {
    PinholeCamera c;
    c.width = 346;
    c.height = 260;
    c.fx = 226.38;
    c.fy = 226.15;
    c.cx = cx;
    c.cy = 133.7;
    c.distortion = DistortionModel::kRadTan;
    c.coeffs = {-0.048, 0.079, -0.0003, 0.0004};
    return c;
  };
  StereoRig rig;
  rig.left = cam(173.6);
  rig.right = cam(170.1);
  rig.T_right_left = SE3(ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.005)), Eigen::Vector3d(-0.1, 0.002, 0.001));
  rig.events_rectified = false;
  rig.has_right = true;
  const Status s = rig.ComputeRectification();
  if (!s.ok()) std::abort();
  return rig;
}

inline EventStream Stream(std::initializer_list<Event> events) {
  EventStream s;
  for (const Event& e : events) s.Append(e);
  return s;
}

}  // namespace test
}  // namespace evtrack
