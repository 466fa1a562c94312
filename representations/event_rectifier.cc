#include "representations/event_rectifier.h"

#include <cmath>
#include <string>

#include "core/status.h"

namespace evtrack {

std::vector<uint8_t> RectifiedValidMask(const StereoRig& rig, CameraSide side) {
  const PinholeCamera& rect = rig.rectified;
  std::vector<uint8_t> mask(static_cast<size_t>(rect.width) * rect.height, 1);
  if (rig.events_rectified) return mask;
  const PinholeCamera& raw = rig.raw(side);
  for (int y = 0; y < rect.height; ++y)
    for (int x = 0; x < rect.width; ++x) {
      const Eigen::Vector2d p = rig.UnrectifyPixel(side, Eigen::Vector2d(x, y));
      mask[static_cast<size_t>(y) * rect.width + x] =
          std::isfinite(p.x()) && std::isfinite(p.y()) && raw.InImage(p.x(), p.y()) ? 1 : 0;
    }
  return mask;
}

EventRectifier::EventRectifier(const StereoRig& rig, CameraSide side) {
  const PinholeCamera& raw = rig.raw(side);
  raw_width_ = raw.width;
  raw_height_ = raw.height;
  width_ = rig.rectified.width;
  height_ = rig.rectified.height;
  if (raw_width_ <= 0 || raw_height_ <= 0 || width_ <= 0 || height_ <= 0)
    throw Error("event rectifier: camera sizes must be positive (raw " + std::to_string(raw_width_) + "x" +
                std::to_string(raw_height_) + ", rectified " + std::to_string(width_) + "x" +
                std::to_string(height_) + ")");
  if (raw_width_ > 65536 || raw_height_ > 65536)
    throw Error("event rectifier: raw image larger than 65536 pixels");
  lut_.assign(static_cast<size_t>(raw_width_) * raw_height_, -1);
  if (rig.events_rectified) {
    // Raw pixels are rectified pixels already.
    for (int y = 0; y < raw_height_ && y < height_; ++y)
      for (int x = 0; x < raw_width_ && x < width_; ++x)
        lut_[static_cast<size_t>(y) * raw_width_ + x] = y * width_ + x;
  } else {
    const std::vector<Eigen::Vector2f> rect = rig.RectificationLut(side);
    for (size_t i = 0; i < rect.size(); ++i) {
      const Eigen::Vector2f& r = rect[i];
      if (!std::isfinite(r.x()) || !std::isfinite(r.y())) continue;
      const int xr = static_cast<int>(std::floor(r.x() + 0.5f));
      const int yr = static_cast<int>(std::floor(r.y() + 0.5f));
      if (xr < 0 || yr < 0 || xr >= width_ || yr >= height_) continue;
      lut_[i] = yr * width_ + xr;
    }
  }
  valid_ = RectifiedValidMask(rig, side);
}

}  // namespace evtrack
