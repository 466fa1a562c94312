#include "solvers/mapping/event_denoising.h"

#include <algorithm>

namespace evtrack {

std::vector<uint8_t> DenoiseEvents(const uint16_t* x, const uint16_t* y, const std::vector<size_t>& idx,
                                   int width, int height) {
  std::vector<uint8_t> keep(idx.size(), 0);
  if (width <= 0 || height <= 0) return keep;
  std::vector<uint8_t> img(static_cast<size_t>(width) * height, 0);
  for (size_t i : idx)
    if (x[i] < width && y[i] < height) img[static_cast<size_t>(y[i]) * width + x[i]] = 1;
  for (size_t k = 0; k < idx.size(); ++k) {
    const int cx = x[idx[k]], cy = y[idx[k]];
    if (cx >= width || cy >= height) continue;
    int set = 0;
    for (int dy = -1; dy <= 1; ++dy) {
      const int r = std::min(std::max(cy + dy, 0), height - 1);
      for (int dx = -1; dx <= 1; ++dx) {
        const int c = std::min(std::max(cx + dx, 0), width - 1);
        set += img[static_cast<size_t>(r) * width + c];
      }
    }
    keep[k] = set >= 5;
  }
  return keep;
}

}  // namespace evtrack
