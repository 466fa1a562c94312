#pragma once
// Robust-loss factory: a ceres::LossFunction by name and scale.
//
// `scale` is in residual (intensity, 0..255) units: the residual magnitude at
// which the loss departs from the quadratic, e.g. Huber 50 as ESVO. With
// s = r^2 and a = scale (Ceres' conventions, rho(s) ~ s for small s):
//   none    rho = s                                   (CreateLoss returns nullptr)
//   huber   rho = s (s <= a^2), 2 a sqrt(s) - a^2
//   cauchy  rho = a^2 log(1 + s / a^2)
//   tukey   rho = a^2/3 (1 - (1 - s/a^2)^3) (s <= a^2), a^2/3
//   softl1  rho = 2 a^2 (sqrt(1 + s/a^2) - 1)
//   arctan  rho = a^2 atan(s / a^2)   (Ceres ArctanLoss(a^2): its parameter is in s units)
// The caller owns the returned object; it is immutable and may be shared by
// any number of residual blocks (use Problem::Options::loss_function_ownership
// = DO_NOT_TAKE_OWNERSHIP).
#include <ceres/loss_function.h>

#include <memory>
#include <string>
#include <vector>

namespace evtrack {

inline constexpr double kDefaultHuberScale = 50.0;

// Throws evtrack::Error for an unknown name (listing the valid ones) or a
// scale that is not finite and > 0 (checked for "none" too).
std::unique_ptr<ceres::LossFunction> CreateLoss(const std::string& name, double scale);
std::vector<std::string> LossNames();
// False (and *why set) for an unknown name or a bad scale; for Options::Check.
bool CheckLoss(const std::string& name, double scale, std::string* why);

}  // namespace evtrack
