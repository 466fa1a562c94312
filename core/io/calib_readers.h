#pragma once
// Calibration files of the public datasets -> the core StereoRig.
//
// ESVO camera YAML (esvo_core/calib/<dataset>/{left,right}.yaml; ROS
// camera_info style): image_width, image_height, camera_matrix, distortion_model
// (plumb_bob | equidistant), distortion_coefficients, rectification_matrix,
// projection_matrix (each {rows, cols, data}), T_right_left (3x4 or 4x4, raw
// left -> raw right, metres). The published rectification is used as is:
// R_rect_* = rectification_matrix, `rectified` from the left projection
// matrix, baseline = -P_right[0][3] / P_right[0][0].
//
// Kalibr camchain (MVSEC camchain-imucam-*.yaml): cam0 / cam1 with
// intrinsics [fu, fv, pu, pv], resolution [w, h], distortion_model
// (equidistant | radtan), distortion_coeffs, cam1.T_cn_cnm1 (4x4, cam0 ->
// cam1 = T_right_left); optional per-camera rectification_matrix (3x3) and
// projection_matrix (3x4) as MVSEC adds them - otherwise the rectification is
// computed (StereoRig::ComputeRectification).
//
// DSEC cam_to_cam.yaml: intrinsics.cam0 (left event camera), cam3 (right event
// camera), camRect0 (rectified left, camera_matrix [fx, fy, cx, cy]),
// extrinsics T_10, T_21, T_32 (4x4) and R_rect0, R_rect3 (3x3):
// T_right_left = T_32 * T_21 * T_10, baseline = -(R_rect3 * t_30).x.
//
// Matrices may be written as {rows, cols, data}, a flat list or a list of rows.
// Errors name the file and the key. Unknown keys are tolerated (these are
// other projects' files).
#include <yaml-cpp/yaml.h>

#include <string>

#include "core/camera.h"
#include "core/status.h"

namespace evtrack {

// One ESVO camera file (left or right) -> camera + its R and P.
struct RosCameraCalib {
  PinholeCamera camera;  // raw camera (distortion from the file)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
  bool has_T_right_left = false;
  SE3 T_right_left;
};
Status ParseRosCameraYaml(const YAML::Node& node, const std::string& where, RosCameraCalib* out);
// Builds the rig from left + right ROS-style camera calibrations (the
// T_right_left of the left one, else of the right one; both missing:
// derived from R and P, exact for a rectified pair).
Status RigFromRosCameras(const RosCameraCalib& left, const RosCameraCalib& right, const std::string& where,
                         StereoRig* rig);

Status ReadEsvoCalib(const std::string& left_yaml, const std::string& right_yaml, StereoRig* rig);
Status ReadKalibrCamchain(const std::string& path, StereoRig* rig);
Status ReadDsecCamToCam(const std::string& path, StereoRig* rig);

// Any of the above or the project's calib.yaml, by `format` ("esvo", "kalibr",
// "dsec", "evtrack"; empty: detected from the keys). For "esvo" the path is
// the left file; the right file is the same path with the last "left"
// replaced by "right".
Status ReadCalibrationFile(const std::string& path, const std::string& format, StereoRig* rig);

// Matrix helper shared with the dataset configs.
Status ReadYamlMatrix(const YAML::Node& node, const std::string& where, int rows, int cols,
                      Eigen::MatrixXd* m);

}  // namespace evtrack
