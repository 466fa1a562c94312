#include "representations/tracking_image.h"

#include <glog/logging.h>

namespace evtrack {

TrackingImage::TrackingImage(int width, int height, std::vector<float> values, std::vector<uint8_t> valid,
                             int64_t t_ns, ImageKind kind)
    : width_(width),
      height_(height),
      t_ns_(t_ns),
      kind_(kind),
      values_(std::move(values)),
      valid_(std::move(valid)) {
  CHECK_GT(width_, 0);
  CHECK_GT(height_, 0);
  CHECK_EQ(values_.size(), static_cast<size_t>(width_) * height_);
  if (valid_.empty()) valid_.assign(values_.size(), 1);
  CHECK_EQ(valid_.size(), values_.size());
  grid_ = std::make_unique<Grid>(values_.data(), 0, height_, 0, width_);
  interpolator_ = std::make_unique<Interpolator>(*grid_);
}

}  // namespace evtrack
