#include "solvers/mapping/block_matching.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace evtrack {

double ZnccCost(const float* a, const float* b, int n) {
  double ma = 0, mb = 0;
  for (int i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double va = 0, vb = 0;
  for (int i = 0; i < n; ++i) {
    va += (a[i] - ma) * (a[i] - ma);
    vb += (b[i] - mb) * (b[i] - mb);
  }
  const double sa = std::sqrt(va / n) + 1e-6, sb = std::sqrt(vb / n) + 1e-6;
  double dot = 0;
  for (int i = 0; i < n; ++i) dot += ((a[i] - ma) / sa) * ((b[i] - mb) / sb);
  return 0.5 * (1.0 - dot / n);
}

namespace {

struct Searcher {
  const float* right;
  int width, hx, hy, n;
  int x, y;
  const double* tmpl;  // normalised template (zero mean, divided by its std)
  // Cost of disparity d (the patch centred at x - d must be valid).
  double Cost(int d) const {
    const int x0 = x - d - hx;
    double s = 0, s2 = 0, dot = 0;
    int k = 0;
    for (int r = -hy; r <= hy; ++r) {
      const float* row = right + static_cast<size_t>(y + r) * width + x0;
      for (int c = 0; c < 2 * hx + 1; ++c, ++k) {
        const double b = row[c];
        s += b;
        s2 += b * b;
        dot += tmpl[k] * b;
      }
    }
    const double mb = s / n;
    const double var = std::max(0.0, s2 / n - mb * mb);
    const double sb = std::sqrt(var) + 1e-6;
    // sum_i a_i (b_i - mb) / sb with sum_i a_i = 0.
    return 0.5 * (1.0 - dot / (sb * n));
  }
  bool Valid(int d, int w) const { return x - d - hx >= 1 && x - d + hx <= w - 2; }
};

}  // namespace

BlockMatchResult MatchOnEpipolarLine(const float* left, const float* right, int width, int height, int x,
                                     int y, const BlockMatchOptions& o, BlockMatch* match) {
  const int hx = (o.patch_x - 1) / 2, hy = (o.patch_y - 1) / 2;
  if (x - hx < 1 || y - hy < 1 || x + hx > width - 2 || y + hy > height - 2)
    return BlockMatchResult::kOutside;
  const int n = o.patch_x * o.patch_y;
  double tmpl[1024];
  std::vector<double> big;
  double* t = tmpl;
  if (n > 1024) {
    big.resize(n);
    t = big.data();
  }
  int flat = 0, k = 0;
  double mean = 0;
  for (int r = -hy; r <= hy; ++r) {
    const float* row = left + static_cast<size_t>(y + r) * width + (x - hx);
    for (int c = 0; c < o.patch_x; ++c, ++k) {
      t[k] = row[c];
      mean += row[c];
      if (row[c] < 1.0f) ++flat;
    }
  }
  if (flat > o.max_flat_fraction * n) return BlockMatchResult::kFlat;
  mean /= n;
  double var = 0;
  for (int i = 0; i < n; ++i) var += (t[i] - mean) * (t[i] - mean);
  const double sa = std::sqrt(var / n) + 1e-6;
  for (int i = 0; i < n; ++i) t[i] = (t[i] - mean) / sa;

  Searcher s{right, width, hx, hy, n, x, y, t};
  double best = 1.0;
  int best_d = -1;
  for (int d = o.min_disparity; d <= o.max_disparity; d += o.step) {
    if (!s.Valid(d, width)) continue;
    const double c = s.Cost(d);
    if (c <= best) {
      best = c;
      best_d = d;
    }
  }
  if (best_d < 0) return BlockMatchResult::kNoMatch;
  if (o.step > 1) {
    if (!s.Valid(best_d - o.step, width) || !s.Valid(best_d + o.step, width) ||
        best_d - o.step < o.min_disparity)
      return BlockMatchResult::kNoMatch;
    const int center = best_d;
    for (int d = std::max(0, center - (o.step - 1)); d <= center + (o.step - 1); ++d) {
      if (d == center || !s.Valid(d, width)) continue;
      const double c = s.Cost(d);
      if (c <= best) {
        best = c;
        best_d = d;
      }
    }
  }
  if (!(best <= o.zncc_threshold)) return BlockMatchResult::kNoMatch;
  match->disparity = best_d;
  match->cost = best;
  return BlockMatchResult::kMatched;
}

}  // namespace evtrack
