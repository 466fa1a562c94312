#pragma once
// Temporal-stereo residual of the stereo mapper (ESVO's depth problem) for one
// left event, as a Ceres cost function.
//
// Parameter: ONE block of size 1, the inverse depth rho (1/m) of the event in
// its OWN view (the rectified left camera at the event's time, T_world_view).
// Residuals: patch_x * patch_y (row-major over the patch, x = column fastest).
//
// Warp: the event's rectified pixel x_view is back-projected at rho,
//   p_view = (K^-1 [x_view; 1]) / rho,
// moved into the frame of the time surfaces (rectified left camera at the TS
// time, "cur"): p_cur = R_cur_view p_view + t_cur_view, and projected into the
// rectified left and right cameras (the right one sits at x = +baseline):
//   x1 = pi(p_cur),  x2 = pi(p_cur - [b, 0, 0]).
// The raw residual of patch offset (dx, dy), dx in [-(patch_x-1)/2, ..],
//   r = TS_left(x1 + (dx, dy)) - TS_right(x2 + (dx, dy))
// samples both POSITIVE time surfaces (0..255) with the project's bicubic
// sampler (TrackingImage; a whole patch at once with SamplePatch where its
// support lies inside the image), so d r / d rho is exact.
//
// Student-t weighting (ESVO: nu = 2.1897, initial scale 16.6397): the scale is
// re-estimated on the patch's raw residuals by the fixed point
//   s2 <- mean_i r_i^2 (nu + 1) / (nu + r_i^2 / s2)   (until |change| <= 5 %),
// then w_i = (nu + 1) / (nu + r_i^2 / s2) and the returned residuals are
// sqrt(w_i) r_i with Jacobian sqrt(w_i) dr_i/drho (iteratively reweighted
// least squares: the weights are constant within one evaluation).
// If rho <= 0, the point is behind the cur camera, or either patch leaves the
// image, every residual is sqrt(w(255)) * 255 with w from the initial scale
// and the Jacobian is zero (leaving the image never lowers the cost).
//
// Ownership: `left`, `right` and `cam` must outlive the cost function.
#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "representations/tracking_image.h"

namespace evtrack {

struct DepthResidualOptions {
  int patch_x = 15;       // odd, columns (along the epipolar line)
  int patch_y = 7;        // odd, rows
  bool student_t = true;  // false: plain least squares (w = 1)
  double nu = 2.1897;
  double scale = 16.6397;  // initial Student-t scale, intensity units
  int size() const { return patch_x * patch_y; }
};

// Re-estimated Student-t scale^2 of residuals r[0..n) (ESVO's fixed point,
// starting from scale0^2); weights w[0..n) if w != null.
double StudentTScale2(const double* r, int n, double nu, double scale0, double* w);

class DepthResidual : public ceres::CostFunction {
 public:
  // cam: rectified camera (both sides); baseline_m > 0; T_cur_view maps the
  // event's view into the TS frame; x_view: rectified pixel of the event.
  DepthResidual(const TrackingImage& left, const TrackingImage& right, const PinholeCamera& cam,
                double baseline_m, const SE3& T_cur_view, const Eigen::Vector2d& x_view,
                const DepthResidualOptions& options);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  // Raw residuals r (size()) and dr/drho (may be null) at rho; false (and
  // r = 255, dr = 0) if the warp is invalid (see the header comment).
  bool Raw(double rho, double* r, double* dr_drho) const;
  // The two warped patch centres and their derivatives d x / d rho (any may be null).
  bool Warp(double rho, Eigen::Vector2d* x1, Eigen::Vector2d* x2, Eigen::Vector2d* dx1,
            Eigen::Vector2d* dx2) const;
  // Weighted residuals and Jacobian (what Evaluate returns); J may be null.
  // Returns false for an invalid warp.
  bool Weighted(double rho, double* r, double* J) const;

  int size() const { return options_.size(); }
  const DepthResidualOptions& options() const { return options_; }

 private:
  const TrackingImage& left_;
  const TrackingImage& right_;
  const PinholeCamera& cam_;
  double baseline_m_;
  Eigen::Matrix3d R_cur_view_;
  Eigen::Vector3d t_cur_view_;
  Eigen::Vector3d m_view_;  // K^-1 [x_view; 1]
  DepthResidualOptions options_;
  mutable std::vector<double> scratch_;
  mutable std::vector<double> patch_;  // both patches' samples and SamplePatch's scratch
};

}  // namespace evtrack
