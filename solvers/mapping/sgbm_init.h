#pragma once
// Dense disparity of a rectified positive time-surface pair with OpenCV's
// StereoSGBM, as ESVO's mapper initialises: the float images (0..255) are
// rounded to 8 bits; StereoSGBM(minDisparity 0, num_disparities, block,
// P1 = 8 block^2, P2 = 32 block^2, disp12MaxDiff -1, preFilterCap 0,
// uniqueness_ratio). Output: disparity in pixels per rectified pixel
// (row-major), negative where SGBM found none.
#include <vector>

namespace evtrack {

struct SgbmOptions {
  int num_disparities = 48;
  int block_size = 11;
  int uniqueness_ratio = 11;
};

std::vector<float> SgbmDisparity(const std::vector<float>& left, const std::vector<float>& right, int width,
                                 int height, const SgbmOptions& options);

}  // namespace evtrack
