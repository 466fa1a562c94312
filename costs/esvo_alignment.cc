#include "costs/esvo_alignment.h"

#include <algorithm>
#include <cmath>

#include "core/projection.h"
#include "costs/alignment_cost.h"

namespace evtrack {

const char* EsvoSamplingName(EsvoSampling s) {
  return s == EsvoSampling::kBilinearSobel ? "bilinear_sobel" : "bicubic";
}

bool ParseEsvoSampling(const std::string& name, EsvoSampling* s) {
  if (name == "bicubic") {
    *s = EsvoSampling::kBicubic;
    return true;
  }
  if (name == "bilinear_sobel") {
    *s = EsvoSampling::kBilinearSobel;
    return true;
  }
  return false;
}

namespace {
// BORDER_REFLECT_101 index (OpenCV's default border): -1 -> 1, n -> n - 2.
inline int Reflect101(int i, int n) {
  if (n == 1) return 0;
  if (i < 0) return -i;
  if (i >= n) return 2 * n - 2 - i;
  return i;
}
}  // namespace

EsvoSobelImage::EsvoSobelImage(const TrackingImage& image) : image_(image) {
  const int w = image.width(), h = image.height();
  gx_.assign(static_cast<size_t>(w) * h, 0.f);
  gy_.assign(gx_.size(), 0.f);
  const std::vector<float>& I = image.values();
  for (int y = 0; y < h; ++y) {
    const int ym = Reflect101(y - 1, h), yp = Reflect101(y + 1, h);
    for (int x = 0; x < w; ++x) {
      const int xm = Reflect101(x - 1, w), xp = Reflect101(x + 1, w);
      auto at = [&](int xx, int yy) { return static_cast<double>(I[static_cast<size_t>(yy) * w + xx]); };
      const double dx = (at(xp, ym) - at(xm, ym)) + 2.0 * (at(xp, y) - at(xm, y)) + (at(xp, yp) - at(xm, yp));
      const double dy = (at(xm, yp) - at(xm, ym)) + 2.0 * (at(x, yp) - at(x, ym)) + (at(xp, yp) - at(xp, ym));
      gx_[static_cast<size_t>(y) * w + x] = static_cast<float>(dx);
      gy_[static_cast<size_t>(y) * w + x] = static_cast<float>(dy);
    }
  }
}

bool EsvoSobelImage::Bilinear(const std::vector<float>& plane, double u, double v, double* out) const {
  const int w = image_.width(), h = image_.height();
  // reprojection(): isValidPatch with a 1x1 patch.
  if (!(u >= 0.0 && u <= w - 1.0 && v >= 0.0 && v <= h - 1.0)) return false;
  const int xt = static_cast<int>(u), yt = static_cast<int>(v);
  if (!image_.valid().empty() && image_.valid()[static_cast<size_t>(yt) * w + xt] == 0) return false;
  // patchInterpolation(): the 2x2 block at floor(u, v) must lie inside.
  const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
  if (x0 + 1 >= w || y0 + 1 >= h) return false;
  const double fx = u - x0, fy = v - y0;
  auto at = [&](int xx, int yy) { return static_cast<double>(plane[static_cast<size_t>(yy) * w + xx]); };
  const double top = (1.0 - fx) * at(x0, y0) + fx * at(x0 + 1, y0);
  const double bottom = (1.0 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1);
  *out = (1.0 - fy) * top + fy * bottom;
  return true;
}

SE3 EsvoWarp(const SE3& T_ref_cur, const Vector6d& x) {
  const Eigen::Matrix3d dR = CayleyToRotation(x.head<3>());
  const Eigen::Matrix3d R = T_ref_cur.rotation();
  const Eigen::Matrix3d R_cur_ref = R.transpose() * dR.transpose();
  return SE3(R_cur_ref, -R_cur_ref * (x.tail<3>() + dR * T_ref_cur.translation()));
}

SE3 EsvoUpdate(const SE3& T_ref_cur, const Vector6d& x) {
  const Eigen::Matrix3d dR = CayleyToRotation(x.head<3>());
  return SE3(dR * T_ref_cur.rotation(), x.tail<3>() + dR * T_ref_cur.translation());
}

namespace {
// Bicubic residual and image gradient at p_cur (the alignment cost's rule:
// blank 255 outside, Catmull-Rom overshoot clamped).
bool BicubicAt(const TrackingImage& image, const PinholeCamera& cam, const Eigen::Vector3d& p_cur, double* r,
               double* gu, double* gv) {
  double u, v;
  if (!ProjectRectified(cam, p_cur, &u, &v) || !image.IsValid(u, v)) {
    *r = kBlankResidual;
    return false;
  }
  double val, du = 0.0, dv = 0.0;
  image.Sample(u, v, &val, gu ? &du : nullptr, gv ? &dv : nullptr);
  if (val > kBlankResidual) {
    val = kBlankResidual;
    du = dv = 0.0;
  }
  *r = val;
  if (gu) *gu = du;
  if (gv) *gv = dv;
  return true;
}
}  // namespace

bool EsvoResidual(const TrackingImage& image, const EsvoSobelImage* sobel, const PinholeCamera& cam,
                  const Eigen::Vector3d& p_ref, const SE3& T_cur_ref, double* r) {
  const Eigen::Vector3d p_cur = T_cur_ref * p_ref;
  if (sobel == nullptr) return BicubicAt(image, cam, p_cur, r, nullptr, nullptr);
  double u, v;
  if (!ProjectRectified(cam, p_cur, &u, &v) || !sobel->Bilinear(image.values(), u, v, r)) {
    *r = kBlankResidual;
    return false;
  }
  return true;
}

bool EsvoResidualAndRow(const TrackingImage& image, const EsvoSobelImage* sobel, const PinholeCamera& cam,
                        const Eigen::Vector3d& p_ref, const SE3& T_ref_cur, double* r, double* row) {
  std::fill(row, row + 6, 0.0);
  const Eigen::Matrix3d Rt = T_ref_cur.rotation().transpose();
  const Eigen::Vector3d p_cur = Rt * (p_ref - T_ref_cur.translation());
  if (sobel == nullptr) {
    double gu, gv;
    if (!BicubicAt(image, cam, p_cur, r, &gu, &gv)) return false;
    // p_cur(x) = R^T (R(c)^T (p_ref - dt) - t): d/dc = 2 R^T [p_ref]x, d/ddt = -R^T.
    const Eigen::Vector3d w = PullBackImageGradient(cam, p_cur, gu, gv);  // dr/dp_cur
    const Eigen::Vector3d a = Rt.transpose() * w;                         // (R^T)^T w = R w
    const Eigen::Vector3d dc = 2.0 * a.cross(p_ref);                      // a^T 2 [p]x c = 2 (a x p) . c
    row[0] = dc.x();
    row[1] = dc.y();
    row[2] = dc.z();
    row[3] = -a.x();
    row[4] = -a.y();
    row[5] = -a.z();
    return true;
  }
  double u, v;
  if (!ProjectRectified(cam, p_cur, &u, &v) || !sobel->Bilinear(image.values(), u, v, r)) {
    *r = kBlankResidual;
    return false;
  }
  double gx, gy;
  sobel->Bilinear(sobel->gx(), u, v, &gx);
  sobel->Bilinear(sobel->gy(), u, v, &gy);
  const Eigen::RowVector2d grad(gx / 8.0, gy / 8.0);
  // The original's small-motion chain, at the REFERENCE point:
  // grad * dPi(p_ref) * R^T diag(1/fx, 1/fy) * dPi(p_ref) * [-2[p_ref]x, I] * z, negated.
  const Eigen::Matrix<double, 2, 3> dpi = ProjectRectifiedJacobian(cam, p_ref);
  Eigen::Matrix<double, 3, 2> inv_pi = Eigen::Matrix<double, 3, 2>::Zero();
  inv_pi(0, 0) = 1.0 / cam.fx;
  inv_pi(1, 1) = 1.0 / cam.fy;
  const Eigen::RowVector3d g3 = grad * dpi * (Rt * inv_pi) * dpi * p_ref.z();
  Eigen::Matrix<double, 3, 6> dT;
  dT.leftCols<3>() = -2.0 * Hat(p_ref);
  dT.rightCols<3>().setIdentity();
  const Eigen::Matrix<double, 1, 6> J = -g3 * dT;
  for (int k = 0; k < 6; ++k) row[k] = J(k);
  return true;
}

}  // namespace evtrack
