#include "representations/tracking_image.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

namespace evtrack {
namespace {

// A smooth-ish, non-separable test pattern.
std::unique_ptr<TrackingImage> Pattern(int w, int h, std::vector<uint8_t> valid = {}) {
  std::vector<float> v(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      v[y * w + x] = static_cast<float>(128 + 60 * std::sin(0.3 * x + 0.1 * y) +
                                        40 * std::cos(0.17 * x * 0.5 - 0.4 * y));
  return std::make_unique<TrackingImage>(w, h, std::move(v), std::move(valid), 42);
}

TEST(TrackingImage, AtIntegerPixelsValueIsGridAndDerivativesAreCentralDifferences) {
  const int w = 30, h = 20;
  const auto img = Pattern(w, h);
  for (int y = 2; y < h - 2; ++y)
    for (int x = 2; x < w - 2; ++x) {
      double v, dx, dy;
      img->Sample(x, y, &v, &dx, &dy);
      EXPECT_NEAR(v, img->at(x, y), 1e-4);
      EXPECT_NEAR(dx, 0.5 * (img->at(x + 1, y) - img->at(x - 1, y)), 1e-4) << x << "," << y;
      EXPECT_NEAR(dy, 0.5 * (img->at(x, y + 1) - img->at(x, y - 1)), 1e-4) << x << "," << y;
    }
}

TEST(TrackingImage, DerivativesMatchFiniteDifferencesOfTheInterpolant) {
  const auto img = Pattern(30, 20);
  const double h = 1e-5;
  for (double y = 2.1; y < 17.5; y += 1.37)
    for (double x = 2.3; x < 27.5; x += 1.91) {
      double v, dx, dy, vxp, vxm, vyp, vym;
      img->Sample(x, y, &v, &dx, &dy);
      img->Sample(x + h, y, &vxp, nullptr, nullptr);
      img->Sample(x - h, y, &vxm, nullptr, nullptr);
      img->Sample(x, y + h, &vyp, nullptr, nullptr);
      img->Sample(x, y - h, &vym, nullptr, nullptr);
      EXPECT_NEAR(dx, (vxp - vxm) / (2 * h), 1e-3) << x << "," << y;
      EXPECT_NEAR(dy, (vyp - vym) / (2 * h), 1e-3) << x << "," << y;
      // The value lies within the range of the 4x4 neighbourhood (no wild overshoot).
      EXPECT_GT(v, 0.0);
      EXPECT_LT(v, 255.0);
    }
}

TEST(TrackingImage, JetSampleAgreesWithDoubleSample) {
  const auto img = Pattern(30, 20);
  using J = ceres::Jet<double, 2>;
  const double x = 11.37, y = 7.81;
  J jx(x, 0), jy(y, 1), jv;
  img->Sample(jx, jy, &jv);
  double v, dx, dy;
  img->Sample(x, y, &v, &dx, &dy);
  EXPECT_NEAR(jv.a, v, 1e-9);
  EXPECT_NEAR(jv.v[0], dx, 1e-9);
  EXPECT_NEAR(jv.v[1], dy, 1e-9);
}

TEST(TrackingImage, SamplePatchGivesTheBitsOfSampleCellAtEveryPatchPoint) {
  const int w = 30, h = 20, nx = 5, ny = 3;
  const auto img = Pattern(w, h);
  std::vector<double> scratch(2 * nx * (ny + 3)), v(nx * ny), dx(nx * ny), dy(nx * ny), v2(nx * ny);
  const int c0 = 4, r0 = 6;
  const double fx = 0.375, fy = 0.8125;  // exact in binary: c + fx - c == fx
  const int base = (r0 - 1) * w + (c0 - 1);
  TrackingImage::SamplePatch(img->values().data(), base, w, nx, ny, fx, fy, scratch.data(), v.data(),
                             dx.data(), dy.data());
  TrackingImage::SamplePatch(img->values().data(), base, w, nx, ny, fx, fy, scratch.data(), v2.data(),
                             nullptr, nullptr);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double ev, edx, edy;
      img->Sample(c0 + i + fx, r0 + j + fy, &ev, &edx, &edy);
      const int k = j * nx + i;
      EXPECT_EQ(v[k], ev) << i << "," << j;  // the same arithmetic: the same bits
      EXPECT_EQ(dx[k], edx) << i << "," << j;
      EXPECT_EQ(dy[k], edy) << i << "," << j;
      EXPECT_EQ(v2[k], ev);
    }
}

TEST(TrackingImage, OutsideTheMaskOrImageIsInvalid) {
  const int w = 10, h = 8;
  std::vector<uint8_t> valid(w * h, 1);
  for (int y = 0; y < h; ++y) valid[y * w + 0] = valid[y * w + 1] = 0;  // left two columns masked
  const auto img = Pattern(w, h, valid);
  EXPECT_FALSE(img->IsValid(0.0, 3.0));
  EXPECT_FALSE(img->IsValid(1.4, 3.0));  // nearest pixel (1, 3) masked
  EXPECT_TRUE(img->IsValid(1.6, 3.0));   // nearest pixel (2, 3)
  EXPECT_TRUE(img->IsValid(9.0, 7.0));
  EXPECT_FALSE(img->IsValid(9.01, 3.0));  // beyond the last column
  EXPECT_FALSE(img->IsValid(5.0, -0.01));
  EXPECT_FALSE(img->IsValid(std::nan(""), 3.0));
  EXPECT_EQ(img->t_ns(), 42);
  // Empty mask = all valid.
  const auto all = Pattern(w, h);
  EXPECT_TRUE(all->IsValid(0.0, 0.0));
}

}  // namespace
}  // namespace evtrack
