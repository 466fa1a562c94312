#pragma once
// EventRectifier: raw event pixel -> rectified pixel, through a lookup table
// computed once from the StereoRig (StereoRig::RectificationLut).
//
// Why a lookup table and not an image remap: the time surface is per-pixel
// state (latest timestamp). Remapping a TS image every frame (as ESVO does
// with cv::remap) costs O(W*H) per frame and bilinearly mixes timestamps of
// neighbouring pixels across edges; rectifying each event costs one table
// read (O(1) per event), is exact up to the final rounding, and serves the
// EM identically. Each event lands on the NEAREST rectified pixel
// (round(x), round(y)), pixel centres at integer coordinates; the EM of the
// reference floors instead, a bias of half a pixel that we avoid.
//
// Memory: one int32 per raw pixel (~360 KB at 346x260).
#include <cstdint>
#include <vector>

#include "core/camera.h"

namespace evtrack {

class EventRectifier {
 public:
  // Throws evtrack::Error if the raw or rectified camera has no size.
  EventRectifier(const StereoRig& rig, CameraSide side);

  int raw_width() const { return raw_width_; }
  int raw_height() const { return raw_height_; }
  int width() const { return width_; }    // rectified
  int height() const { return height_; }  // rectified

  // Row-major index (y * width() + x) of the rectified pixel nearest to the
  // rectified position of raw pixel (x, y); -1 if (x, y) is outside the raw
  // sensor or rectifies outside the rectified image.
  int32_t Index(uint16_t x, uint16_t y) const {
    if (x >= raw_width_ || y >= raw_height_) return -1;
    return lut_[static_cast<size_t>(y) * raw_width_ + x];
  }
  // Validity mask of the rectified image (1 where a rectified pixel maps back
  // inside the raw image of this camera), width()*height(), row-major.
  const std::vector<uint8_t>& valid_mask() const { return valid_; }

 private:
  int raw_width_ = 0, raw_height_ = 0, width_ = 0, height_ = 0;
  std::vector<int32_t> lut_;
  std::vector<uint8_t> valid_;
};

// The rectified validity mask of camera `side` (StereoRig::RectifiedValidMask
// generalised to either camera): 1 where the rectified pixel maps back inside
// the raw image of that camera.
std::vector<uint8_t> RectifiedValidMask(const StereoRig& rig, CameraSide side);

}  // namespace evtrack
