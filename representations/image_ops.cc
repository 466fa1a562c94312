#include "representations/image_ops.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace evtrack {
namespace {

// Reflect-101 index into [0, n).
inline int Reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) {
    if (i < 0) i = -i;
    if (i >= n) i = 2 * n - 2 - i;
  }
  return i;
}

}  // namespace

bool CheckBlurOptions(int kernel_size, double sigma, std::string* why) {
  if (kernel_size < 1 || kernel_size % 2 == 0 || kernel_size > 31) {
    *why = "blur_kernel must be an odd size in 1..31 (1 = no blur), got " + std::to_string(kernel_size);
    return false;
  }
  if (!std::isfinite(sigma) || sigma > 100) {
    *why = "blur_sigma must be a finite number <= 100 (<= 0: from the kernel size), got " +
           std::to_string(sigma);
    return false;
  }
  return true;
}

std::vector<float> GaussianKernel(int size, double sigma) {
  CHECK(size >= 1 && size % 2 == 1) << "Gaussian kernel size must be odd, got " << size;
  const cv::Mat k = cv::getGaussianKernel(size, sigma, CV_32F);
  std::vector<float> taps(size);
  for (int i = 0; i < size; ++i) taps[i] = k.at<float>(i);
  return taps;
}

GaussianBlurNegative::GaussianBlurNegative(int width, int height, int kernel_size, double sigma)
    : width_(width), height_(height), radius_(kernel_size / 2), kernel_(GaussianKernel(kernel_size, sigma)) {
  CHECK_GT(width_, 0);
  CHECK_GT(height_, 0);
  tmp_.resize(static_cast<size_t>(width_) * height_);
}

void GaussianBlurNegative::Blur(const float* in, float* out) { Run(in, out, false); }
void GaussianBlurNegative::BlurNegative(const float* in, float* out) { Run(in, out, true); }

namespace {

// Horizontal pass of one row. R == 2 (the default 5x5): taps written out,
// one store per pixel; otherwise generic radius r_dyn, accumulated tap by tap.
template <int R>
void HorizontalRow(const float* __restrict src, float* __restrict dst, int w, const float* k, int r_dyn) {
  const int r = R > 0 ? R : r_dyn;
  const int ks = 2 * r + 1;
  const int x_lo = std::min(r, w), x_hi = std::max(x_lo, w - r);
  for (int x = 0; x < x_lo; ++x) {
    float s = 0.f;
    for (int j = 0; j < ks; ++j) s += k[j] * src[Reflect101(x + j - r, w)];
    dst[x] = s;
  }
  if (R == 2) {
    const float k0 = k[0], k1 = k[1], k2 = k[2], k3 = k[3], k4 = k[4];
    for (int x = x_lo; x < x_hi; ++x)
      dst[x] = k0 * src[x - 2] + k1 * src[x - 1] + k2 * src[x] + k3 * src[x + 1] + k4 * src[x + 2];
  } else {
    for (int x = x_lo; x < x_hi; ++x) dst[x] = 0.f;
    for (int j = 0; j < ks; ++j) {
      const float kj = k[j];
      const float* s = src + (j - r);
      for (int x = x_lo; x < x_hi; ++x) dst[x] += kj * s[x];
    }
  }
  for (int x = x_hi; x < w; ++x) {
    float s = 0.f;
    for (int j = 0; j < ks; ++j) s += k[j] * src[Reflect101(x + j - r, w)];
    dst[x] = s;
  }
}

// Vertical pass of one output row from the rows of tmp it needs.
template <int R>
void VerticalRow(const float* tmp, float* __restrict dst, int w, int h, int y, const float* k, int r_dyn,
                 bool negative) {
  const int r = R > 0 ? R : r_dyn;
  const float bias = negative ? 255.f : 0.f, sign = negative ? -1.f : 1.f;
  if (R == 2) {
    const float* __restrict a = tmp + static_cast<size_t>(Reflect101(y - 2, h)) * w;
    const float* __restrict b = tmp + static_cast<size_t>(Reflect101(y - 1, h)) * w;
    const float* __restrict c = tmp + static_cast<size_t>(y) * w;
    const float* __restrict d = tmp + static_cast<size_t>(Reflect101(y + 1, h)) * w;
    const float* __restrict e = tmp + static_cast<size_t>(Reflect101(y + 2, h)) * w;
    const float k0 = k[0], k1 = k[1], k2 = k[2], k3 = k[3], k4 = k[4];
    for (int x = 0; x < w; ++x)
      dst[x] = bias + sign * (k0 * a[x] + k1 * b[x] + k2 * c[x] + k3 * d[x] + k4 * e[x]);
    return;
  }
  const int ks = 2 * r + 1;
  const float* row0 = tmp + static_cast<size_t>(Reflect101(y - r, h)) * w;
  for (int x = 0; x < w; ++x) dst[x] = k[0] * row0[x];
  for (int j = 1; j < ks; ++j) {
    const float kj = k[j];
    const float* row = tmp + static_cast<size_t>(Reflect101(y + j - r, h)) * w;
    for (int x = 0; x < w; ++x) dst[x] += kj * row[x];
  }
  for (int x = 0; x < w; ++x) dst[x] = bias + sign * dst[x];
}

template <int R>
void SeparableBlur(const float* in, float* out, float* tmp, int w, int h, const float* k, int r,
                   bool negative) {
  for (int y = 0; y < h; ++y)
    HorizontalRow<R>(in + static_cast<size_t>(y) * w, tmp + static_cast<size_t>(y) * w, w, k, r);
  for (int y = 0; y < h; ++y) VerticalRow<R>(tmp, out + static_cast<size_t>(y) * w, w, h, y, k, r, negative);
}

}  // namespace

void GaussianBlurNegative::Run(const float* in, float* out, bool negative) {
  CHECK(in != out) << "GaussianBlurNegative: in and out must differ";
  const int w = width_, h = height_, r = radius_;
  const size_t n = static_cast<size_t>(w) * h;
  if (r == 0) {
    if (negative)
      NegativeImage(in, n, out);
    else
      std::copy(in, in + n, out);
    return;
  }
  const float* k = kernel_.data();
  if (r == 2)
    SeparableBlur<2>(in, out, tmp_.data(), w, h, k, r, negative);
  else
    SeparableBlur<0>(in, out, tmp_.data(), w, h, k, r, negative);
}

void GaussianBlur(const float* in, int width, int height, int kernel_size, double sigma, float* out) {
  GaussianBlurNegative f(width, height, kernel_size, sigma);
  f.Blur(in, out);
}

void NegativeImage(const float* in, size_t n, float* out) {
  for (size_t i = 0; i < n; ++i) out[i] = 255.f - in[i];
}

std::vector<float> NegativeImage(const std::vector<float>& in) {
  std::vector<float> out(in.size());
  NegativeImage(in.data(), in.size(), out.data());
  return out;
}

void MedianFilter(const float* in, int width, int height, int size, float* out) {
  CHECK(size == 3 || size == 5) << "median filter size must be 3 or 5, got " << size;
  const cv::Mat src(height, width, CV_32F, const_cast<float*>(in));
  cv::Mat dst;
  cv::medianBlur(src, dst, size);
  std::copy(dst.ptr<float>(0), dst.ptr<float>(0) + static_cast<size_t>(width) * height, out);
}

}  // namespace evtrack
