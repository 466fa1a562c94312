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
  double best = 1.0, subpixel = -1.0;
  int best_d = -1;
  if (o.step == 1) {
    // All disparities at once: per template pixel, one pass over the
    // candidates (independent accumulators, so the loop vectorises), and
    // box sums of the right strip's column sums for the means and stds.
    const int dlo = std::max(o.min_disparity, x + hx - (width - 2)),
              dhi = std::min(o.max_disparity, x - hx - 1);
    if (dhi < dlo) return BlockMatchResult::kNoMatch;
    const int nd = dhi - dlo + 1;
    double acc[256];
    std::vector<double> acc_big;
    double* a = acc;
    if (nd > 256) {
      acc_big.resize(nd);
      a = acc_big.data();
    }
    std::fill(a, a + nd, 0.0);
    // Candidate k has disparity dhi - k; its patch starts at column x0 + k.
    const int x0 = x - dhi - hx, ncols = nd + o.patch_x - 1;
    double cs[512], cs2[512];
    std::vector<double> cs_big;
    double *c1 = cs, *c2 = cs2;
    if (ncols > 512) {
      cs_big.resize(2 * ncols);
      c1 = cs_big.data();
      c2 = cs_big.data() + ncols;
    }
    std::fill(c1, c1 + ncols, 0.0);
    std::fill(c2, c2 + ncols, 0.0);
    int k = 0;
    for (int r = -hy; r <= hy; ++r) {
      const float* row = right + static_cast<size_t>(y + r) * width + x0;
      for (int c = 0; c < ncols; ++c) {
        const double b = row[c];
        c1[c] += b;
        c2[c] += b * b;
      }
      for (int c = 0; c < o.patch_x; ++c, ++k) {
        const double tv = t[k];
        const float* rc = row + c;
        for (int j = 0; j < nd; ++j) a[j] += tv * rc[j];
      }
    }
    double s1 = 0, s2 = 0;
    for (int c = 0; c < o.patch_x - 1; ++c) {
      s1 += c1[c];
      s2 += c2[c];
    }
    // Scan by increasing disparity (k = nd - 1 .. 0), as the scalar search.
    double b1s[256], b2s[256];
    std::vector<double> box_big;
    double *box1 = b1s, *box2 = b2s;
    if (nd > 256) {
      box_big.resize(2 * nd);
      box1 = box_big.data();
      box2 = box_big.data() + nd;
    }
    for (int j = 0; j < nd; ++j) {
      s1 += c1[j + o.patch_x - 1];
      s2 += c2[j + o.patch_x - 1];
      box1[j] = s1;
      box2[j] = s2;
      s1 -= c1[j];
      s2 -= c2[j];
    }
    for (int j = nd - 1; j >= 0; --j) {
      const double mb = box1[j] / n;
      const double sb = std::sqrt(std::max(0.0, box2[j] / n - mb * mb)) + 1e-6;
      a[j] = 0.5 * (1.0 - a[j] / (sb * n));  // a[j] now holds the cost
      if (a[j] <= best) {
        best = a[j];
        best_d = dhi - j;
      }
    }
    subpixel = best_d;
    const int jb = dhi - best_d;
    if (jb >= 1 && jb + 1 < nd) {
      const double cm = a[jb + 1], cp = a[jb - 1];  // disparity - 1, + 1
      const double den = cm - 2.0 * best + cp;
      if (den > 1e-12) subpixel += std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5);
    }
  } else {
    for (int d = o.min_disparity; d <= o.max_disparity; d += o.step) {
      if (!s.Valid(d, width)) continue;
      const double c = s.Cost(d);
      if (c <= best) {
        best = c;
        best_d = d;
      }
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
  match->subpixel_disparity = o.step == 1 ? subpixel : best_d;
  return BlockMatchResult::kMatched;
}

}  // namespace evtrack
