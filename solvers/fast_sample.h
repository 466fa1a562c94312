#pragma once
// Fast path of TrackingImage::Sample for the solvers' own per-point loops
// (degeneracy check, inlier count): Ceres' BiCubicInterpolator formula
// (Catmull-Rom / CubicHermiteSpline, clamped grid) evaluated inline on the
// float grid when the 4x4 neighbourhood lies inside the image, the generic
// Sample() otherwise. Same values and derivatives as Sample() up to rounding
// (tested against it), about twice as fast.
#include <cmath>
#include <cstddef>

#include "representations/tracking_image.h"

namespace evtrack {
namespace internal {

// Ceres' CubicHermiteSpline (Catmull-Rom) on 4 samples at -1, 0, 1, 2.
inline void Hermite(double p0, double p1, double p2, double p3, double x, double* f, double* dfdx) {
  const double a = 0.5 * (-p0 + 3.0 * p1 - 3.0 * p2 + p3);
  const double b = 0.5 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3);
  const double c = 0.5 * (-p0 + p2);
  *f = p1 + x * (c + x * (b + x * a));
  if (dfdx) *dfdx = c + x * (2.0 * b + 3.0 * a * x);
}

// (x, y) = (column, row); v, dx, dy must be non-null.
inline void FastSample(const TrackingImage& image, double x, double y, double* v, double* dx, double* dy) {
  const int c = static_cast<int>(std::floor(x)), r = static_cast<int>(std::floor(y));
  const int W = image.width();
  if (c < 1 || r < 1 || c + 2 >= W || r + 2 >= image.height()) {
    image.Sample(x, y, v, dx, dy);
    return;
  }
  const double fx = x - c, fy = y - r;
  const float* g = image.values().data() + static_cast<size_t>(r - 1) * W + (c - 1);
  double f[4], df[4];
  for (int k = 0; k < 4; ++k, g += W) Hermite(g[0], g[1], g[2], g[3], fx, &f[k], &df[k]);
  double dummy;
  Hermite(f[0], f[1], f[2], f[3], fy, v, dy);
  Hermite(df[0], df[1], df[2], df[3], fy, dx, &dummy);
}

}  // namespace internal
}  // namespace evtrack
