#pragma once
// The project's calib.yaml <-> StereoRig (core/camera.h).
//
//   stereo: true                  # false: monocular (no `right`, no T_right_left)
//   events_rectified: true        # event pixels are already rectified
//   cameras:
//     left:
//       resolution: [346, 260]    # width, height (pixels)
//       intrinsics: [fx, fy, cx, cy]
//       distortion_model: none    # none | radtan | equidistant
//       distortion_coeffs: []     # radtan k1 k2 p1 p2 [k3]; equidistant k1..k4
//       R_rect: [9 values]        # row-major, p_rect = R_rect * p_raw
//       P_rect: [12 values]       # row-major 3x4 projection of the rectified camera
//     right: { same keys }
//   T_right_left: [16 values]     # row-major 4x4, raw left -> raw right (metres)
//
// The rectified pinhole is taken from the left P_rect (fx = P[0], fy = P[5],
// cx = P[2], cy = P[6], the left resolution); the baseline from the right
// P_rect: b = -P[3] / P[0] (the right rectified camera sits at x = +b).
// Reading throws evtrack::Error naming the file and the key (config.h rules).
#include <string>

#include "core/camera.h"
#include "core/status.h"

namespace evtrack {

Status ReadProjectCalib(const std::string& path, StereoRig* rig);
Status WriteProjectCalib(const std::string& path, const StereoRig& rig);
// The YAML text WriteProjectCalib writes (deterministic, 17 significant digits).
std::string ProjectCalibYaml(const StereoRig& rig);

}  // namespace evtrack
