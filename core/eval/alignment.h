#pragma once
// Alignment of an estimated trajectory to ground truth before the absolute
// error is computed, as in rpg_trajectory_evaluation (align_utils.py):
// find (s, R, t) with  p_gt ~ s * R * p_est + t  over all matched positions.
//
//  * kSe3:    Umeyama (1991) with s = 1.
//  * kSim3:   Umeyama with the scale estimated.
//  * kPosYaw: translation + rotation about the world z axis only, s = 1
//             (Umeyama with the rotation restricted to yaw; for VIO-style
//             gravity-aligned frames).
//  * kNone:   identity.
// The aligned estimate is T_world_cam' = [R t] * T_world_cam with its
// translation scaled: p' = s R p + t, R_world_cam' = R R_world_cam.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/status.h"

namespace evtrack {

enum class AlignmentMethod { kSe3, kSim3, kPosYaw, kNone };

// "se3" | "sim3" | "posyaw" | "none"; false for anything else.
bool ParseAlignmentMethod(const std::string& name, AlignmentMethod* method);
const char* AlignmentMethodName(AlignmentMethod method);

// p_gt = scale * R * p_est + t.
struct Similarity3 {
  double scale = 1.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d Apply(const Eigen::Vector3d& p_est) const { return scale * (R * p_est) + t; }
  // The aligned pose (rotation R applied, translation s R p + t).
  SE3 Apply(const SE3& T_world_cam) const {
    return SE3(R * T_world_cam.rotation(), Apply(T_world_cam.translation()));
  }
};

// Umeyama's closed form: minimises sum |model_i - (s R data_i + t)|^2.
// known_scale fixes s = 1; yaw_only restricts R to a rotation about z.
// Errors: size mismatch, fewer than 2 points (3 for a rotation), or (with the
// scale free) data with no spread.
Status UmeyamaAlignment(const std::vector<Eigen::Vector3d>& model, const std::vector<Eigen::Vector3d>& data,
                        bool known_scale, bool yaw_only, Similarity3* out);

// Dispatches on the method (p_gt = model, p_est = data).
Status AlignPositions(AlignmentMethod method, const std::vector<Eigen::Vector3d>& p_gt,
                      const std::vector<Eigen::Vector3d>& p_est, Similarity3* out);

// AlignPositions, then the RMSE of |p_gt_i - (s R p_est_i + t)| [m]: the ATE
// of EvaluateTrajectory and the objective of FitTimeOffset.
Status AlignedTranslationRmse(AlignmentMethod method, const std::vector<Eigen::Vector3d>& p_gt,
                              const std::vector<Eigen::Vector3d>& p_est, Similarity3* alignment,
                              double* rmse_m);

}  // namespace evtrack
