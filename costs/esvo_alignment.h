#pragma once
// The original's tracking problem (gogojjh/ESVO_extension, built on HKUST
// ESVO), for evtrack's literal mode: esvo_core/src/core/RegProblemLM.cpp
// (residual, Jacobian, warping, update) and RegProblemSolverLM.cpp (the
// degeneracy check's J). Used by the esvo_batched solver
// (solvers/lean_solver.h) and the esvo_literal lambda (solvers/degeneracy.h).
//
// State: T_ref_cur (the original's R_, t_). Increment x = [c; dt] (Cayley
// vector c, R(c) of core/geometry.h, rotation 2|c| rad; dt metres) composed
// on the LEFT of T_ref_cur: T_ref_cur <- (R(c) R, dt + R(c) t)
// (addMotionUpdate); the warp at x is T_cur_ref(x) = (R^T R(c)^T,
// -R^T R(c)^T (dt + R(c) t)) (getWarpingTransformation).
//
// Residual of a point p_ref: the negative image at pi(T_cur_ref(x) p_ref);
// 255 (and a zero Jacobian row) where it does not project inside the image
// and its mask. Two ways to sample it (tracker.sampling):
//   kBicubic        evtrack's: TrackingImage::Sample (bicubic), and the exact
//                   derivative of that residual with respect to x at x = 0;
//   kBilinearSobel  the original's: the value interpolated bilinearly, the
//                   gradient the bilinear interpolation of the 3x3 Sobel of
//                   the negative image divided by 8, chained with the
//                   original's small-motion projection Jacobian evaluated at
//                   p_ref (RegProblemLM::df); validity as its reprojection()
//                   + patchInterpolation() (x in [0, w-1], y in [0, h-1],
//                   mask at the truncated pixel, floor(x) + 1 < w,
//                   floor(y) + 1 < h).
// Every Jacobian row is at x = 0 (the original asserts that).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "representations/tracking_image.h"

namespace evtrack {

enum class EsvoSampling { kBicubic, kBilinearSobel };
const char* EsvoSamplingName(EsvoSampling s);                      // "bicubic" | "bilinear_sobel"
bool ParseEsvoSampling(const std::string& name, EsvoSampling* s);  // false if unknown

// The 3x3 Sobel derivatives of a negative image (cv::Sobel, ksize 3, border
// BORDER_REFLECT_101, NOT divided by 8), one float plane each, row-major.
// Keeps a reference to `image` (it must outlive this object).
class EsvoSobelImage {
 public:
  explicit EsvoSobelImage(const TrackingImage& image);
  const TrackingImage& image() const { return image_; }
  const std::vector<float>& gx() const { return gx_; }
  const std::vector<float>& gy() const { return gy_; }
  // The original's validity and bilinear interpolation of `plane` at (u, v);
  // false = not valid (residual 255).
  bool Bilinear(const std::vector<float>& plane, double u, double v, double* out) const;

 private:
  const TrackingImage& image_;
  std::vector<float> gx_, gy_;
};

// T_cur_ref of increment x at state T_ref_cur (getWarpingTransformation).
SE3 EsvoWarp(const SE3& T_ref_cur, const Vector6d& x);
// T_ref_cur after increment x (addMotionUpdate).
SE3 EsvoUpdate(const SE3& T_ref_cur, const Vector6d& x);

// Residual of p_ref at T_cur_ref (bicubic when sobel is null, else the
// original's bilinear); false = invalid (r = 255).
bool EsvoResidual(const TrackingImage& image, const EsvoSobelImage* sobel, const PinholeCamera& cam,
                  const Eigen::Vector3d& p_ref, const SE3& T_cur_ref, double* r);

// Residual and the 1x6 Jacobian row d r / d x at x = 0 at state T_ref_cur
// (sobel null: exact bicubic derivative; else the original's df()). Row zero
// when invalid. Returns validity.
bool EsvoResidualAndRow(const TrackingImage& image, const EsvoSobelImage* sobel, const PinholeCamera& cam,
                        const Eigen::Vector3d& p_ref, const SE3& T_ref_cur, double* r, double* row);

}  // namespace evtrack
