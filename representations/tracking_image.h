#pragma once
// TrackingImage: a float image in RECTIFIED left- (or right-) camera pixels
// that the solvers sample: either the "negative" tracking image
// Ibar = 255 - G * I onto which the map is warped (0 = strong recent events,
// 255 = blank; kind kNegative), or a positive image I (0..255, the time
// surface the stereo mapper matches; kind kPositive). A contiguous row-major
// float grid plus a validity mask (1 inside the rectified image).
//
// Pixel convention: x = column, y = row. Ceres' interpolator takes (row, col):
// this class is the only place that swaps them.
//
// Sampling: ONE bicubic sampler for the whole program (cost, degeneracy
// analyser, point selection, snapshots, mapper): Catmull-Rom, the formula of
// Ceres' BiCubicInterpolator (CubicHermiteSpline on a clamped grid), inlined
// where the 4x4 neighbourhood lies inside the image and Ceres' own
// interpolator at the borders. Derivatives are those of the interpolant, so
// they are exactly consistent with the sampled values (no separate Sobel
// gradient). SampleCeres() is the Ceres reference (tests), Sample<Jet>() the
// autodiff path.
//
// Ownership: the grid points into values_ and the interpolator refers to the
// grid, so a TrackingImage is neither copyable nor movable; hold it by
// std::unique_ptr / std::shared_ptr.
#include <ceres/cubic_interpolation.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace evtrack {

enum class ImageKind { kNegative, kPositive };

class TrackingImage {
 public:
  using Grid = ceres::Grid2D<float, 1>;
  using Interpolator = ceres::BiCubicInterpolator<Grid>;

  // values: width*height, row-major; valid: same size (empty = all valid).
  TrackingImage(int width, int height, std::vector<float> values, std::vector<uint8_t> valid, int64_t t_ns,
                ImageKind kind = ImageKind::kNegative);
  TrackingImage(const TrackingImage&) = delete;
  TrackingImage& operator=(const TrackingImage&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  int64_t t_ns() const { return t_ns_; }
  ImageKind kind() const { return kind_; }
  const std::vector<float>& values() const { return values_; }
  const std::vector<uint8_t>& valid() const { return valid_; }
  float at(int x, int y) const { return values_[static_cast<size_t>(y) * width_ + x]; }
  // For a builder that recycles an image only it still holds
  // (shared_ptr::use_count() == 1, so no reader can see the change): the
  // value buffer to overwrite in place and the image's new time. Size, mask,
  // kind and interpolator stay (representations/time_surface.cc).
  float* RecycleValues(int64_t t_ns) {
    t_ns_ = t_ns;
    return values_.data();
  }

  // True if (x, y) lies inside [0, w-1] x [0, h-1] and its nearest pixel is
  // inside the mask.
  bool IsValid(double x, double y) const {
    if (!(x >= 0.0 && y >= 0.0 && x <= width_ - 1.0 && y <= height_ - 1.0)) return false;
    const int xi = static_cast<int>(x + 0.5), yi = static_cast<int>(y + 0.5);
    return valid_[static_cast<size_t>(yi) * width_ + xi] != 0;
  }
  // Bicubic value and derivatives d/dx (column) and d/dy (row); either
  // derivative pointer may be null.
  void Sample(double x, double y, double* value, double* dvalue_dx, double* dvalue_dy) const {
    const int c = static_cast<int>(std::floor(x)), r = static_cast<int>(std::floor(y));
    if (c < 1 || r < 1 || c + 2 >= width_ || r + 2 >= height_) {
      SampleCeres(x, y, value, dvalue_dx, dvalue_dy);
      return;
    }
    SampleInterior(c, r, x - c, y - r, value, dvalue_dx, dvalue_dy);
  }
  // True if Sample(x, y) takes the inlined path: the 4x4 neighbourhood of
  // (c, r) = floor(x, y) lies inside the image.
  bool IsInterior(int c, int r) const { return c >= 1 && r >= 1 && c + 2 < width_ && r + 2 < height_; }
  // Sample's inlined path at cell (c, r) (IsInterior), fractions fx, fy in
  // [0, 1).
  void SampleInterior(int c, int r, double fx, double fy, double* value, double* dvalue_dx,
                      double* dvalue_dy) const {
    SampleCell(values_.data(), (r - 1) * width_ + (c - 1), width_, fx, fy, value, dvalue_dx, dvalue_dy);
  }
  // The same on a raw grid: 4x4 taps values[base + k * stride + j]
  // (base = top-left tap), indexed (not pointer-stepped) and branch-free so
  // that a loop over many points vectorises with gathers
  // (costs/alignment_cost.cc); the same arithmetic, so the same bits.
  static void SampleCell(const float* values, int base, int stride, double fx, double fy, double* value,
                         double* dvalue_dx, double* dvalue_dy) {
    double f[4], df[4];
    for (int k = 0; k < 4; ++k) {
      const int o = base + k * stride;
      Hermite(values[o], values[o + 1], values[o + 2], values[o + 3], fx, &f[k], &df[k]);
    }
    Hermite(f[0], f[1], f[2], f[3], fy, value, dvalue_dy);
    if (dvalue_dx != nullptr) Hermite(df[0], df[1], df[2], df[3], fy, dvalue_dx, nullptr);
  }
  // A patch of nx x ny samples on a raw grid at integer offsets from one cell:
  // sample (i, j) is SampleCell(values, base + j * stride + i, stride, fx, fy)
  // (value[j * nx + i], row-major; derivatives may be null), the same bits,
  // but each row's 1-D interpolation is computed once for the ny + 3 rows
  // instead of 4 times. scratch: 2 * nx * (ny + 3) doubles.
  static void SamplePatch(const float* values, int base, int stride, int nx, int ny, double fx, double fy,
                          double* scratch, double* value, double* dvalue_dx, double* dvalue_dy) {
    double* h = scratch;                   // (ny + 3) x nx: 1-D values along x
    double* dh = scratch + nx * (ny + 3);  // their d/dx
    for (int k = 0; k < ny + 3; ++k) {
      const float* row = values + base + k * stride;
      for (int i = 0; i < nx; ++i)
        Hermite(row[i], row[i + 1], row[i + 2], row[i + 3], fx, &h[k * nx + i], &dh[k * nx + i]);
    }
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const double* c = h + j * nx + i;
        double* dy = dvalue_dy != nullptr ? &dvalue_dy[j * nx + i] : nullptr;
        Hermite(c[0], c[nx], c[2 * nx], c[3 * nx], fy, &value[j * nx + i], dy);
        if (dvalue_dx != nullptr) {
          const double* d = dh + j * nx + i;
          Hermite(d[0], d[nx], d[2 * nx], d[3 * nx], fy, &dvalue_dx[j * nx + i], nullptr);
        }
      }
    }
  }
  // Ceres' BiCubicInterpolator on the same grid (the reference of Sample).
  void SampleCeres(double x, double y, double* value, double* dvalue_dx, double* dvalue_dy) const {
    double dx, dy;
    interpolator_->Evaluate(y, x, value, &dy, &dx);
    if (dvalue_dx != nullptr) *dvalue_dx = dx;
    if (dvalue_dy != nullptr) *dvalue_dy = dy;
  }
  // Same for Jets (autodiff).
  template <typename T>
  void Sample(const T& x, const T& y, T* value) const {
    interpolator_->Evaluate(y, x, value);
  }

 private:
  // Ceres' CubicHermiteSpline (Catmull-Rom) on samples at -1, 0, 1, 2.
  static void Hermite(double p0, double p1, double p2, double p3, double x, double* f, double* dfdx) {
    const double a = 0.5 * (-p0 + 3.0 * p1 - 3.0 * p2 + p3);
    const double b = 0.5 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3);
    const double c = 0.5 * (-p0 + p2);
    *f = p1 + x * (c + x * (b + x * a));
    if (dfdx != nullptr) *dfdx = c + x * (2.0 * b + 3.0 * a * x);
  }

  int width_, height_;
  int64_t t_ns_;
  ImageKind kind_;
  std::vector<float> values_;
  std::vector<uint8_t> valid_;
  std::unique_ptr<Grid> grid_;
  std::unique_ptr<Interpolator> interpolator_;
};

}  // namespace evtrack
