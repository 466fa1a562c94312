#pragma once
// ZNCC block matching along the rectified epipolar line (ESVO's EventBM).
//
// The template is the patch_x x patch_y patch of the LEFT positive time
// surface centred on integer pixel (x, y); candidates are the patches of the
// RIGHT one centred on (x - d, y) for disparities d = min_disparity,
// min_disparity + step, ... <= max_disparity. Cost of a candidate:
//   c = 0.5 (1 - ZNCC),  ZNCC = sum_i a_i b_i / N,
// a, b the patches normalised to zero mean and unit std (std + 1e-6, as
// ESVO). With step > 1 the best coarse candidate must have both coarse
// neighbours inside the image and is then refined with step 1 over
// +-(step - 1). Accepted if the best cost <= zncc_threshold. Patches must lie
// one pixel inside the image (the refinement samples around them); a
// template with more than max_flat_fraction of its pixels < 1 (no events) is
// skipped. Images: row-major float, 0..255, both width x height.
#include <cstdint>

namespace evtrack {

struct BlockMatchOptions {
  int patch_x = 15;
  int patch_y = 7;
  int min_disparity = 1;
  int max_disparity = 40;
  int step = 1;
  double zncc_threshold = 0.1;
  double max_flat_fraction = 0.95;
};

enum class BlockMatchResult { kMatched, kOutside, kFlat, kNoMatch };

struct BlockMatch {
  int disparity = 0;  // x_left - x_right, pixels
  double cost = 1.0;  // 0.5 (1 - ZNCC) of the best candidate
  // disparity + the vertex of the parabola through the costs at disparity
  // -1, 0, +1 (clamped to +-0.5; = disparity when a neighbour is missing):
  // a sub-pixel start for the refinement (step 1 only).
  double subpixel_disparity = 0.0;
};

BlockMatchResult MatchOnEpipolarLine(const float* left, const float* right, int width, int height, int x,
                                     int y, const BlockMatchOptions& options, BlockMatch* match);

// 0.5 (1 - ZNCC) of two patches of n values (the formula above).
double ZnccCost(const float* a, const float* b, int n);

}  // namespace evtrack
