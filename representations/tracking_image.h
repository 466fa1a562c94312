#pragma once
// TrackingImage: the "negative" image Ibar = 255 - G * I onto which the map is
// warped (0 = strong recent events, 255 = blank). A contiguous row-major float
// grid in RECTIFIED left-camera pixels, plus a validity mask (1 inside the
// rectified image), wrapped for Ceres as Grid2D + BiCubicInterpolator.
//
// Pixel convention: x = column, y = row. Ceres' interpolator takes (row, col):
// Sample() is the only place that swaps them. Derivatives come from the
// bicubic (Catmull-Rom) interpolator itself, so they are exactly consistent
// with the sampled values (no separate Sobel gradient).
//
// Ownership: the grid points into values_ and the interpolator refers to the
// grid, so a TrackingImage is neither copyable nor movable; hold it by
// std::unique_ptr / std::shared_ptr.
#include <ceres/cubic_interpolation.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace evtrack {

class TrackingImage {
 public:
  using Grid = ceres::Grid2D<float, 1>;
  using Interpolator = ceres::BiCubicInterpolator<Grid>;

  // values: width*height, row-major; valid: same size (empty = all valid).
  TrackingImage(int width, int height, std::vector<float> values, std::vector<uint8_t> valid, int64_t t_ns);
  TrackingImage(const TrackingImage&) = delete;
  TrackingImage& operator=(const TrackingImage&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  int64_t t_ns() const { return t_ns_; }
  const std::vector<float>& values() const { return values_; }
  const std::vector<uint8_t>& valid() const { return valid_; }
  float at(int x, int y) const { return values_[static_cast<size_t>(y) * width_ + x]; }

  // True if (x, y) lies inside [0, w-1] x [0, h-1] and its nearest pixel is
  // inside the mask.
  bool IsValid(double x, double y) const {
    if (!(x >= 0.0 && y >= 0.0 && x <= width_ - 1.0 && y <= height_ - 1.0)) return false;
    const int xi = static_cast<int>(x + 0.5), yi = static_cast<int>(y + 0.5);
    return valid_[static_cast<size_t>(yi) * width_ + xi] != 0;
  }
  // Bicubic value and derivatives d/dx (column) and d/dy (row). Any output
  // pointer may be null for the derivatives.
  void Sample(double x, double y, double* value, double* dvalue_dx, double* dvalue_dy) const {
    interpolator_->Evaluate(y, x, value, dvalue_dy, dvalue_dx);
  }
  // Same for Jets (autodiff).
  template <typename T>
  void Sample(const T& x, const T& y, T* value) const {
    interpolator_->Evaluate(y, x, value);
  }

 private:
  int width_, height_;
  int64_t t_ns_;
  std::vector<float> values_;
  std::vector<uint8_t> valid_;
  std::unique_ptr<Grid> grid_;
  std::unique_ptr<Interpolator> interpolator_;
};

}  // namespace evtrack
