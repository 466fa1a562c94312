#include "costs/depth_residual.h"

#include <ceres/loss_function.h>
#include <glog/logging.h>

#include <cmath>

namespace evtrack {

double StudentTScale2(const double* r, int n, double nu, double scale0, double* w) {
  const double s2_init = scale0 * scale0;
  double r2s[512];
  std::vector<double> big;
  double* r2 = r2s;
  if (n > 512) {
    big.resize(n);
    r2 = big.data();
  }
  for (int i = 0; i < n; ++i) r2[i] = r[i] * r[i];
  double s2 = s2_init;
  // Fixed point on the scale (ESVO's DepthProblem): at most 50 rounds, stops
  // when the relative change is <= 5 %. Zero residuals add nothing.
  for (int round = 0; round < 50; ++round) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += r2[i] * s2 / (nu * s2 + r2[i]);
    sum *= nu + 1.0;
    if (sum == 0.0) {
      s2 = s2_init;
      break;
    }
    const double s2_new = sum / n;
    const bool done = std::abs(s2_new - s2) <= 0.05 * s2;
    s2 = s2_new;
    if (done) break;
  }
  if (w != nullptr)
    for (int i = 0; i < n; ++i) w[i] = (nu + 1.0) * s2 / (nu * s2 + r2[i]);
  return s2;
}

DepthResidual::DepthResidual(const TrackingImage& left, const TrackingImage& right, const PinholeCamera& cam,
                             double baseline_m, const SE3& T_cur_view, const Eigen::Vector2d& x_view,
                             const DepthResidualOptions& options)
    : left_(left),
      right_(right),
      cam_(cam),
      baseline_m_(baseline_m),
      R_cur_view_(T_cur_view.rotation()),
      t_cur_view_(T_cur_view.translation()),
      options_(options) {
  CHECK(options.patch_x >= 1 && options.patch_x % 2 == 1 && options.patch_y >= 1 && options.patch_y % 2 == 1)
      << "patch sizes must be odd";
  CHECK_EQ(left.width(), right.width());
  CHECK_EQ(left.height(), right.height());
  m_view_ = Eigen::Vector3d((x_view.x() - cam.cx) / cam.fx, (x_view.y() - cam.cy) / cam.fy, 1.0);
  set_num_residuals(options.size());
  mutable_parameter_block_sizes()->push_back(1);
  scratch_.resize(2 * options.size());
  patch_.resize(6 * options.size() + 2 * options.patch_x * (options.patch_y + 3));
}

bool DepthResidual::Warp(double rho, Eigen::Vector2d* x1, Eigen::Vector2d* x2, Eigen::Vector2d* dx1,
                         Eigen::Vector2d* dx2) const {
  if (!(rho > 0.0)) return false;
  const Eigen::Vector3d p = R_cur_view_ * (m_view_ / rho) + t_cur_view_;
  if (!(p.z() > 1e-3)) return false;
  const double iz = 1.0 / p.z();
  const double u1 = cam_.fx * p.x() * iz + cam_.cx, v = cam_.fy * p.y() * iz + cam_.cy;
  const double u2 = cam_.fx * (p.x() - baseline_m_) * iz + cam_.cx;
  if (x1) *x1 = Eigen::Vector2d(u1, v);
  if (x2) *x2 = Eigen::Vector2d(u2, v);
  if (dx1 || dx2) {
    const Eigen::Vector3d dp = R_cur_view_ * (-m_view_ / (rho * rho));
    const double dv = cam_.fy * (dp.y() * iz - p.y() * dp.z() * iz * iz);
    if (dx1) *dx1 = Eigen::Vector2d(cam_.fx * (dp.x() * iz - p.x() * dp.z() * iz * iz), dv);
    if (dx2) *dx2 = Eigen::Vector2d(cam_.fx * (dp.x() * iz - (p.x() - baseline_m_) * dp.z() * iz * iz), dv);
  }
  const int hx = (options_.patch_x - 1) / 2, hy = (options_.patch_y - 1) / 2;
  const double W = left_.width(), H = left_.height();
  auto inside = [&](double u, double vv) {
    return u - hx >= 0.0 && vv - hy >= 0.0 && u + hx <= W - 1.0 && vv + hy <= H - 1.0;
  };
  return inside(u1, v) && inside(u2, v);
}

bool DepthResidual::Raw(double rho, double* r, double* dr_drho) const {
  const int n = options_.size();
  Eigen::Vector2d x1, x2, dx1, dx2;
  if (!Warp(rho, &x1, &x2, dr_drho ? &dx1 : nullptr, dr_drho ? &dx2 : nullptr)) {
    for (int i = 0; i < n; ++i) r[i] = 255.0;
    if (dr_drho)
      for (int i = 0; i < n; ++i) dr_drho[i] = 0.0;
    return false;
  }
  const int px = options_.patch_x, py = options_.patch_y;
  const int hx = (px - 1) / 2, hy = (py - 1) / 2;
  // The patch's samples share one sub-pixel fraction: interpolate each
  // patch at once (TrackingImage::SamplePatch) where its 4x4 supports lie
  // inside the image, else point by point (Sample's border path).
  double* a = patch_.data();
  double* ax = a + n;
  double* ay = ax + n;
  double* b = ay + n;
  double* bx = b + n;
  double* by = bx + n;
  double* scratch = by + n;
  auto sample = [&](const TrackingImage& img, const Eigen::Vector2d& x, double* v, double* vx, double* vy) {
    const int c = static_cast<int>(std::floor(x.x())), rr = static_cast<int>(std::floor(x.y()));
    if (img.IsInterior(c - hx, rr - hy) && img.IsInterior(c + hx, rr + hy)) {
      TrackingImage::SamplePatch(img.values().data(), (rr - hy - 1) * img.width() + (c - hx - 1), img.width(),
                                 px, py, x.x() - c, x.y() - rr, scratch, v, dr_drho ? vx : nullptr,
                                 dr_drho ? vy : nullptr);
      return;
    }
    int i = 0;
    for (int dy = -hy; dy <= hy; ++dy)
      for (int dx = -hx; dx <= hx; ++dx, ++i)
        img.Sample(x.x() + dx, x.y() + dy, &v[i], dr_drho ? &vx[i] : nullptr, dr_drho ? &vy[i] : nullptr);
  };
  sample(left_, x1, a, ax, ay);
  sample(right_, x2, b, bx, by);
  for (int i = 0; i < n; ++i) r[i] = a[i] - b[i];
  if (dr_drho)
    for (int i = 0; i < n; ++i)
      dr_drho[i] = ax[i] * dx1.x() + ay[i] * dx1.y() - bx[i] * dx2.x() - by[i] * dx2.y();
  return true;
}

bool DepthResidual::Weighted(double rho, double* r, double* J) const {
  const int n = options_.size();
  const bool ok = Raw(rho, r, J);
  if (!options_.student_t) return ok;
  double* w = scratch_.data();
  if (!ok) {
    const double nu = options_.nu, s = options_.scale;
    const double sw = std::sqrt((nu + 1.0) / (nu + (255.0 / s) * (255.0 / s)));
    for (int i = 0; i < n; ++i) r[i] *= sw;
    return false;
  }
  StudentTScale2(r, n, options_.nu, options_.scale, w);
  for (int i = 0; i < n; ++i) {
    const double sw = std::sqrt(w[i]);
    r[i] *= sw;
    if (J) J[i] *= sw;
  }
  return true;
}

bool DepthResidual::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  double* J = (jacobians != nullptr) ? jacobians[0] : nullptr;
  Weighted(parameters[0][0], residuals, J);
  return true;
}

}  // namespace evtrack
