#include "solvers/mapping/sgbm_init.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace evtrack {

namespace {

cv::Mat To8Bit(const std::vector<float>& img, int width, int height) {
  cv::Mat m(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y) {
    uint8_t* row = m.ptr<uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      const float v = img[static_cast<size_t>(y) * width + x];
      row[x] = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
  return m;
}

}  // namespace

std::vector<float> SgbmDisparity(const std::vector<float>& left, const std::vector<float>& right, int width,
                                 int height, const SgbmOptions& o) {
  CHECK_EQ(left.size(), static_cast<size_t>(width) * height);
  CHECK_EQ(right.size(), static_cast<size_t>(width) * height);
  const int b2 = o.block_size * o.block_size;
  cv::Ptr<cv::StereoSGBM> sgbm =
      cv::StereoSGBM::create(0, o.num_disparities, o.block_size, 8 * b2, 32 * b2, -1, 0, o.uniqueness_ratio);
  cv::Mat disp;
  sgbm->compute(To8Bit(left, width, height), To8Bit(right, width, height), disp);  // CV_16S, 1/16 px
  std::vector<float> out(static_cast<size_t>(width) * height, -1.0f);
  for (int y = 0; y < height; ++y) {
    const int16_t* row = disp.ptr<int16_t>(y);
    for (int x = 0; x < width; ++x) out[static_cast<size_t>(y) * width + x] = row[x] / 16.0f;
  }
  return out;
}

}  // namespace evtrack
