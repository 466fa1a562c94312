#include "representations/image_ops.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace evtrack {
namespace {

TEST(GaussianKernel, FiveTapsAreBinomial) {
  const std::vector<float> k = GaussianKernel(5, 0.0);
  ASSERT_EQ(k.size(), 5u);
  const float expected[5] = {1 / 16.f, 4 / 16.f, 6 / 16.f, 4 / 16.f, 1 / 16.f};
  for (int i = 0; i < 5; ++i) EXPECT_FLOAT_EQ(k[i], expected[i]);
  // An explicit sigma gives normalised Gaussian taps.
  const std::vector<float> g = GaussianKernel(7, 1.5);
  EXPECT_NEAR(std::accumulate(g.begin(), g.end(), 0.0), 1.0, 1e-6);
  EXPECT_NEAR(g[3] / g[4], std::exp(1.0 / (2 * 1.5 * 1.5)), 1e-5);
}

TEST(ImageOps, NegativeOfBlankIs255Everywhere) {
  const int w = 31, h = 17;
  std::vector<float> blank(w * h, 0.f), out(w * h, -1.f);
  GaussianBlurNegative f(w, h, 5, 0.0);
  f.BlurNegative(blank.data(), out.data());
  for (float v : out) ASSERT_EQ(v, 255.f);
  for (float v : NegativeImage(blank)) ASSERT_EQ(v, 255.f);
}

TEST(ImageOps, BlurOfImpulseIsOuterProductOfTaps) {
  const int w = 21, h = 15;
  for (const double sigma : {0.0, 2.0}) {
    for (const int ks : {3, 5, 7}) {
      const std::vector<float> k = GaussianKernel(ks, sigma);
      std::vector<float> img(w * h, 0.f), out(w * h);
      img[7 * w + 10] = 100.f;
      GaussianBlur(img.data(), w, h, ks, sigma, out.data());
      const int r = ks / 2;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const int dx = x - 10 + r, dy = y - 7 + r;
          const double expected = (dx >= 0 && dx < ks && dy >= 0 && dy < ks) ? 100.0 * k[dx] * k[dy] : 0.0;
          ASSERT_NEAR(out[y * w + x], expected, 1e-4) << ks << " " << x << "," << y;
        }
    }
  }
}

TEST(ImageOps, BlurBordersReflect101AndKeepConstants) {
  const int w = 9, h = 6;
  std::vector<float> c(w * h, 42.f), out(w * h);
  GaussianBlur(c.data(), w, h, 5, 0.0, out.data());
  for (float v : out) ASSERT_NEAR(v, 42.f, 1e-4);
  // Impulse at the corner (0, 0): with reflect-101 the mirrored samples of
  // pixel 0 are pixels 1, 2 (never 0 again), so pixel 0 sees it through the
  // centre tap only and pixel 1 through the offset-1 tap only.
  std::vector<float> imp(w * h, 0.f);
  imp[0] = 100.f;
  GaussianBlur(imp.data(), w, h, 5, 0.0, out.data());
  EXPECT_NEAR(out[0], 100.0 * 36 / 256, 1e-4);
  EXPECT_NEAR(out[1], 100.0 * 4 / 16 * 6 / 16, 1e-4);
  EXPECT_NEAR(out[w], 100.0 * 4 / 16 * 6 / 16, 1e-4);
  EXPECT_NEAR(out[2 * w + 2], 100.0 * 1 / 256, 1e-4);
  EXPECT_NEAR(out[3], 0.0, 1e-6);
}

TEST(ImageOps, TinyImagesDoNotReadOutOfBounds) {
  for (const int w : {1, 2, 3}) {
    std::vector<float> c(w * 2, 7.f), out(w * 2);
    GaussianBlur(c.data(), w, 2, 5, 0.0, out.data());
    for (float v : out) ASSERT_NEAR(v, 7.f, 1e-4);
  }
}

TEST(ImageOps, MedianFilter3) {
  const int w = 5, h = 5;
  std::vector<float> img(w * h, 10.f);
  img[2 * w + 2] = 200.f;  // salt
  std::vector<float> out(w * h);
  MedianFilter(img.data(), w, h, 3, out.data());
  for (float v : out) ASSERT_EQ(v, 10.f);
}

TEST(ImageOps, CheckBlurOptions) {
  std::string why;
  EXPECT_TRUE(CheckBlurOptions(5, 0.0, &why));
  EXPECT_TRUE(CheckBlurOptions(1, 0.0, &why));
  EXPECT_FALSE(CheckBlurOptions(4, 0.0, &why));
  EXPECT_FALSE(CheckBlurOptions(0, 0.0, &why));
  EXPECT_FALSE(CheckBlurOptions(5, std::nan(""), &why));
}

}  // namespace
}  // namespace evtrack
