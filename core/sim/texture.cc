#include "core/sim/texture.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace evtrack {
namespace sim {

namespace {

// Uniform doubles from a 64-bit engine, independent of the standard library's
// distribution implementations.
class Rng {
 public:
  explicit Rng(uint64_t seed) : e_(seed) {}
  double U() { return static_cast<double>(e_() >> 11) * (1.0 / 9007199254740992.0); }
  double U(double a, double b) { return a + (b - a) * U(); }
  int I(int n) { return static_cast<int>(U() * n) % n; }

 private:
  std::mt19937_64 e_;
};

struct Canvas {
  int w, h;
  std::vector<float> px;
  Canvas(int w_, int h_, float v) : w(w_), h(h_), px(size_t(w_) * h_, v) {}
  void FillRect(double x0, double y0, double x1, double y1, float v) {
    const int a = std::max(0, static_cast<int>(std::floor(std::min(x0, x1))));
    const int b = std::min(w, static_cast<int>(std::ceil(std::max(x0, x1))));
    const int c = std::max(0, static_cast<int>(std::floor(std::min(y0, y1))));
    const int d = std::min(h, static_cast<int>(std::ceil(std::max(y0, y1))));
    for (int y = c; y < d; ++y)
      for (int x = a; x < b; ++x) px[size_t(y) * w + x] = v;
  }
  void FrameRect(double x0, double y0, double x1, double y1, double t, float v) {
    FillRect(x0, y0, x1, y0 + t, v);
    FillRect(x0, y1 - t, x1, y1, v);
    FillRect(x0, y0, x0 + t, y1, v);
    FillRect(x1 - t, y0, x1, y1, v);
  }
  // A straight stroke of half-width r between two points.
  void Line(double xa, double ya, double xb, double yb, double r, float v) {
    const int x0 = std::max(0, static_cast<int>(std::min(xa, xb) - r - 1));
    const int x1 = std::min(w - 1, static_cast<int>(std::max(xa, xb) + r + 1));
    const int y0 = std::max(0, static_cast<int>(std::min(ya, yb) - r - 1));
    const int y1 = std::min(h - 1, static_cast<int>(std::max(ya, yb) + r + 1));
    const double dx = xb - xa, dy = yb - ya, len2 = std::max(1e-9, dx * dx + dy * dy);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px_ = x + 0.5 - xa, py_ = y + 0.5 - ya;
        const double s = std::clamp((px_ * dx + py_ * dy) / len2, 0.0, 1.0);
        const double ex = px_ - s * dx, ey = py_ - s * dy;
        if (ex * ex + ey * ey <= r * r) px[size_t(y) * w + x] = v;
      }
  }
  void Ellipse(double cx, double cy, double rx, double ry, double angle, float v) {
    const double rmax = std::max(rx, ry);
    const int x0 = std::max(0, static_cast<int>(cx - rmax - 1)),
              x1 = std::min(w - 1, static_cast<int>(cx + rmax + 1));
    const int y0 = std::max(0, static_cast<int>(cy - rmax - 1)),
              y1 = std::min(h - 1, static_cast<int>(cy + rmax + 1));
    const double c = std::cos(angle), s = std::sin(angle);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
        const double a = (c * dx + s * dy) / rx, b = (-s * dx + c * dy) / ry;
        if (a * a + b * b <= 1.0) px[size_t(y) * w + x] = v;
      }
  }
  // Separable [1 2 1]/4 blur: removes the hard-edge aliasing of the drawing.
  void Blur121() {
    std::vector<float> tmp(px.size());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int xl = std::max(0, x - 1), xr = std::min(w - 1, x + 1);
        const size_t r = size_t(y) * w;
        tmp[r + x] = 0.25f * px[r + xl] + 0.5f * px[r + x] + 0.25f * px[r + xr];
      }
    for (int y = 0; y < h; ++y) {
      const int yu = std::max(0, y - 1), yd = std::min(h - 1, y + 1);
      for (int x = 0; x < w; ++x)
        px[size_t(y) * w + x] =
            0.25f * tmp[size_t(yu) * w + x] + 0.5f * tmp[size_t(y) * w + x] + 0.25f * tmp[size_t(yd) * w + x];
    }
  }
};

// Value noise on a lattice of spacing `cell` texels, smooth (quintic) interpolation.
class ValueNoise {
 public:
  ValueNoise(uint64_t seed, int w, int h, double cell) : cell_(cell) {
    gw_ = static_cast<int>(w / cell) + 3;
    gh_ = static_cast<int>(h / cell) + 3;
    Rng rng(seed);
    g_.resize(size_t(gw_) * gh_);
    for (float& v : g_) v = static_cast<float>(rng.U(-1, 1));
  }
  float At(double x, double y) const {
    const double gx = x / cell_, gy = y / cell_;
    const int ix = static_cast<int>(gx), iy = static_cast<int>(gy);
    const double fx = gx - ix, fy = gy - iy;
    const double sx = fx * fx * fx * (fx * (fx * 6 - 15) + 10), sy = fy * fy * fy * (fy * (fy * 6 - 15) + 10);
    const float* r0 = &g_[size_t(iy) * gw_ + ix];
    const float* r1 = r0 + gw_;
    const double a = r0[0] + sx * (r0[1] - r0[0]);
    const double b = r1[0] + sx * (r1[1] - r1[0]);
    return static_cast<float>(a + sy * (b - a));
  }

 private:
  double cell_;
  int gw_ = 0, gh_ = 0;
  std::vector<float> g_;
};

}  // namespace

MipTexture::MipTexture(int width, int height, std::vector<float> level0) {
  levels_.push_back({width, height, std::move(level0), 1.0f});
  while (levels_.back().w > 1 || levels_.back().h > 1) {
    const Level& p = levels_.back();
    Level n;
    n.w = std::max(1, p.w / 2);
    n.h = std::max(1, p.h / 2);
    n.data.resize(size_t(n.w) * n.h);
    n.scale = 1.0f / static_cast<float>(1 << levels_.size());
    for (int y = 0; y < n.h; ++y)
      for (int x = 0; x < n.w; ++x) {
        const int x0 = std::min(2 * x, p.w - 1), x1 = std::min(2 * x + 1, p.w - 1);
        const int y0 = std::min(2 * y, p.h - 1), y1 = std::min(2 * y + 1, p.h - 1);
        n.data[size_t(y) * n.w + x] = 0.25f * (p.data[size_t(y0) * p.w + x0] + p.data[size_t(y0) * p.w + x1] +
                                               p.data[size_t(y1) * p.w + x0] + p.data[size_t(y1) * p.w + x1]);
      }
    levels_.push_back(std::move(n));
  }
}

MipTexture MakeOfficeTexture(uint64_t seed, int w, int h, double tpm) {
  Rng rng(seed);
  Canvas c(w, h, 0.5f);
  // Low-frequency shading of the wall (a few percent).
  ValueNoise shade(MixSeed(seed, 7), w, h, 1.5 * tpm);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) c.px[size_t(y) * w + x] = 0.5f + 0.08f * shade.At(x, y);
  const double area_m2 = (w / tpm) * (h / tpm);
  // Large panels (cupboards, whiteboards, windows), then medium items, then small ones.
  const int n_big = static_cast<int>(area_m2 * 0.6), n_mid = static_cast<int>(area_m2 * 10),
            n_small = static_cast<int>(area_m2 * 18), n_lines = static_cast<int>(area_m2 * 6);
  for (int i = 0; i < n_big; ++i) {
    const double sx = rng.U(0.4, 1.2) * tpm, sy = rng.U(0.3, 1.0) * tpm;
    const double x = rng.U(-0.2, 1.0) * w, y = rng.U(-0.2, 1.0) * h;
    const float v = static_cast<float>(rng.U() < 0.5 ? rng.U(0.75, 0.92) : rng.U(0.15, 0.3));
    c.FillRect(x, y, x + sx, y + sy, v);
    c.FrameRect(x, y, x + sx, y + sy, 0.02 * tpm, v > 0.5f ? 0.1f : 0.85f);
    if (rng.U() < 0.4) {  // window / shelf grid
      const int nx = 2 + rng.I(3), ny = 2 + rng.I(3);
      for (int k = 1; k < nx; ++k)
        c.FillRect(x + k * sx / nx - 0.01 * tpm, y, x + k * sx / nx + 0.01 * tpm, y + sy, 0.1f);
      for (int k = 1; k < ny; ++k)
        c.FillRect(x, y + k * sy / ny - 0.01 * tpm, x + sx, y + k * sy / ny + 0.01 * tpm, 0.1f);
    }
  }
  for (int i = 0; i < n_mid; ++i) {
    const double sx = rng.U(0.06, 0.35) * tpm, sy = rng.U(0.06, 0.35) * tpm;
    const double x = rng.U(-0.05, 1.0) * w, y = rng.U(-0.05, 1.0) * h;
    const float v = static_cast<float>(rng.U() < 0.5 ? rng.U(0.05, 0.3) : rng.U(0.7, 0.95));
    if (rng.U() < 0.7)
      c.FillRect(x, y, x + sx, y + sy, v);
    else
      c.FrameRect(x, y, x + sx, y + sy, rng.U(0.008, 0.025) * tpm, v);
  }
  for (int i = 0; i < n_small; ++i) {
    const double s = rng.U(0.015, 0.06) * tpm;
    const double x = rng.U() * w, y = rng.U() * h;
    const float v = static_cast<float>(rng.U() < 0.5 ? rng.U(0.05, 0.25) : rng.U(0.75, 0.95));
    c.FillRect(x, y, x + s * rng.U(0.5, 2.0), y + s, v);
  }
  for (int i = 0; i < n_lines; ++i) {
    const double x = rng.U() * w, y = rng.U() * h;
    const double len = rng.U(0.2, 1.0) * tpm;
    const double ang = rng.U() < 0.6 ? (rng.U() < 0.5 ? 0.0 : M_PI / 2) : rng.U(0, M_PI);
    const float v = static_cast<float>(rng.U() < 0.7 ? rng.U(0.05, 0.2) : rng.U(0.8, 0.95));
    c.Line(x, y, x + len * std::cos(ang), y + len * std::sin(ang), rng.U(0.004, 0.012) * tpm, v);
  }
  c.Blur121();
  return MipTexture(w, h, std::move(c.px));
}

MipTexture MakePosterTexture(uint64_t seed, int w, int h, double tpm) {
  Rng rng(seed);
  Canvas c(w, h, 0.0f);
  // 1/f-like fractal noise: octaves from ~1.2 m down to ~1.5 cm.
  std::vector<ValueNoise> oct;
  std::vector<float> amp;
  double cell = 1.2 * tpm;
  float a = 1.0f;
  for (int k = 0; k < 7 && cell >= 2.0; ++k) {
    oct.emplace_back(MixSeed(seed, 100 + k), w, h, cell);
    amp.push_back(a);
    cell *= 0.5;
    a *= 0.7f;
  }
  double sum = 0, sum2 = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float n = 0;
      for (size_t k = 0; k < oct.size(); ++k) n += amp[k] * oct[k].At(x, y);
      c.px[size_t(y) * w + x] = n;
      sum += n;
      sum2 += double(n) * n;
    }
  const double N = double(w) * h, mean = sum / N, sd = std::sqrt(std::max(1e-12, sum2 / N - mean * mean));
  for (float& v : c.px) v = static_cast<float>(0.5 + 0.42 * std::tanh(2.5 * (v - mean) / sd));
  // Blobs with sharp boundaries (objects in a photograph).
  const int n_blobs = static_cast<int>((w / tpm) * (h / tpm) * 8);
  for (int i = 0; i < n_blobs; ++i) {
    const double r = std::exp(rng.U(std::log(0.02), std::log(0.25))) * tpm;
    // One draw per statement: the evaluation order of a call's arguments is
    // unspecified (clang went left to right, gcc right to left, so the two
    // builds drew different posters). This is gcc's order, which made the
    // cached sequences and the published figures.
    const float v = static_cast<float>(rng.U() < 0.5 ? rng.U(0.05, 0.3) : rng.U(0.7, 0.95));
    const double angle = rng.U(0, M_PI);
    const double ry = r * rng.U(0.4, 1.0);
    const double cy = rng.U() * h;
    const double cx = rng.U() * w;
    c.Ellipse(cx, cy, r, ry, angle, v);
  }
  c.Blur121();
  return MipTexture(w, h, std::move(c.px));
}

MipTexture MakeCheckerTexture(uint64_t seed, int w, int h, double tpm) {
  Rng rng(seed);
  const double square = rng.U(0.13, 0.17) * tpm;
  const double ox = rng.U(0, square), oy = rng.U(0, square);
  Canvas c(w, h, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const long i = static_cast<long>(std::floor((x + 0.5 + ox) / square));
      const long j = static_cast<long>(std::floor((y + 0.5 + oy) / square));
      c.px[size_t(y) * w + x] = ((i + j) & 1) ? 0.9f : 0.1f;
    }
  c.Blur121();
  return MipTexture(w, h, std::move(c.px));
}

}  // namespace sim
}  // namespace evtrack
