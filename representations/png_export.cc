#include "representations/png_export.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

namespace evtrack {

Status WritePng(const std::string& path, int width, int height, const std::vector<float>& values) {
  if (width <= 0 || height <= 0 || values.size() != static_cast<size_t>(width) * height)
    return Status::Error(path + ": image size " + std::to_string(width) + "x" + std::to_string(height) +
                         " does not match " + std::to_string(values.size()) + " values");
  cv::Mat img(height, width, CV_8U);
  for (int y = 0; y < height; ++y) {
    uint8_t* row = img.ptr<uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      const float v = values[static_cast<size_t>(y) * width + x];
      row[x] = std::isfinite(v) ? static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)) : 0;
    }
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, img, {cv::IMWRITE_PNG_COMPRESSION, 3});
  } catch (const cv::Exception& e) {
    return Status::Error(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) return Status::Error(path + ": cannot write PNG (does the folder exist and is it writable?)");
  return Status::Ok();
}

}  // namespace evtrack
