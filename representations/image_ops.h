#pragma once
// Image helpers for tracking images: Gaussian blur, negative, median filter.
// Images are row-major float buffers, x = column, y = row, values 0..255.
// Borders: reflect-101 (OpenCV's default: ... c b | a b c ... ), so a blurred
// constant image stays exactly constant up to rounding.
#include <cstddef>
#include <string>
#include <vector>

namespace evtrack {

// Normalised 1-D Gaussian taps of odd `size`. sigma <= 0 follows OpenCV's
// rule (cv::getGaussianKernel): sizes 1, 3, 5, 7 use the binomial tables
// (5 -> [1 4 6 4 1] / 16, what the reference's GaussianBlur(5x5, 0) uses),
// larger sizes sigma = 0.3 * ((size - 1) / 2 - 1) + 0.8.
std::vector<float> GaussianKernel(int size, double sigma);

// Blur + negative with preallocated scratch, for one image size:
//   out = 255 - G * in    (Negative)
//   out = G * in          (Blur)
// kernel_size 1 = no blur. Separable, hand-written (vectorisable) passes.
class GaussianBlurNegative {
 public:
  GaussianBlurNegative(int width, int height, int kernel_size, double sigma);
  void Blur(const float* in, float* out);
  void BlurNegative(const float* in, float* out);
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<float>& kernel() const { return kernel_; }

 private:
  void Run(const float* in, float* out, bool negative);
  int width_, height_, radius_;
  std::vector<float> kernel_;
  std::vector<float> tmp_;  // horizontal pass result
};

// One-shot Gaussian blur (allocates); `out` may not alias `in`.
void GaussianBlur(const float* in, int width, int height, int kernel_size, double sigma, float* out);

// out[i] = 255 - in[i]; in == out allowed.
void NegativeImage(const float* in, size_t n, float* out);
std::vector<float> NegativeImage(const std::vector<float>& in);

// Median filter of odd size 3 or 5 (OpenCV medianBlur on CV_32F; borders
// replicated); `out` may alias `in`.
void MedianFilter(const float* in, int width, int height, int size, float* out);

// Validates a blur kernel size / sigma pair; returns false with *why.
bool CheckBlurOptions(int kernel_size, double sigma, std::string* why);

}  // namespace evtrack
