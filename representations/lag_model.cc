#include "representations/lag_model.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "representations/image_ops.h"

namespace evtrack {

bool ParseLagCompensation(const std::string& name, LagCompensation* out) {
  if (name == "none") {
    *out = LagCompensation::kNone;
  } else if (name == "predict") {
    *out = LagCompensation::kPredict;
  } else if (name == "warp") {
    *out = LagCompensation::kWarp;
  } else if (name == "warp_point") {
    *out = LagCompensation::kWarpPoint;
  } else if (name == "offset_free") {
    *out = LagCompensation::kOffsetFree;
  } else if (name == "offset_free_predict") {
    *out = LagCompensation::kOffsetFreePredict;
  } else if (name == "predict_age") {
    *out = LagCompensation::kPredictAge;
  } else if (name == "offset_free_predict_age") {
    *out = LagCompensation::kOffsetFreePredictAge;
  } else {
    return false;
  }
  return true;
}

std::string LagCompensationNames() {
  return "none, predict, warp, warp_point, offset_free, offset_free_predict, predict_age or "
         "offset_free_predict_age";
}

bool LagCompensationInTracker(LagCompensation mode) {
  return mode != LagCompensation::kNone && mode != LagCompensation::kOffsetFree;
}

bool LagCompensationPredicts(LagCompensation mode) {
  return mode == LagCompensation::kPredict || mode == LagCompensation::kOffsetFreePredict ||
         LagCompensationMeasuresAge(mode);
}

bool LagCompensationMeasuresAge(LagCompensation mode) {
  return mode == LagCompensation::kPredictAge || mode == LagCompensation::kOffsetFreePredictAge;
}

bool LagCompensationOffsetFree(LagCompensation mode) {
  return mode == LagCompensation::kOffsetFree || mode == LagCompensation::kOffsetFreePredict ||
         mode == LagCompensation::kOffsetFreePredictAge;
}

double OffsetFreeLagS(double normal_speed_px_s, double decay_s) {
  const double v = std::abs(normal_speed_px_s);
  return v * decay_s > 0.5 ? 0.5 / v : decay_s;
}

namespace {

// The standard normal density phi and distribution Phi.
double NormalPdf(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI); }
double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// phi(a) / Phi(a), stable for very negative a.
double MillsRatio(double a) {
  if (a < -30) return -a / (1.0 - 1.0 / (a * a) + 3.0 / (a * a * a * a));  // asymptotic series
  return NormalPdf(a) / NormalCdf(a);
}

}  // namespace

double InverseMillsRatioRoot(double r) {
  CHECK_GT(r, 0.0);
  // MillsRatio decreases from +inf (a -> -inf) to 0 (a -> +inf).
  double lo = -1.0, hi = 1.0;
  while (MillsRatio(lo) < r) lo *= 2;
  while (MillsRatio(hi) > r) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-13 * (1 + std::abs(lo)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (MillsRatio(mid) > r ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double TimeSurfaceLagS(double normal_speed_px_s, double decay_s, double blur_sigma_px) {
  CHECK_GT(decay_s, 0.0);
  CHECK_GE(blur_sigma_px, 0.0);
  const double v = std::abs(normal_speed_px_s);
  if (v == 0) return decay_s;
  if (blur_sigma_px == 0) return 0.0;
  const double r = blur_sigma_px / (v * decay_s);
  const double a = InverseMillsRatioRoot(r);
  // For very slow edges a + r loses digits (a ~ -r + 1/r): use the series.
  const double a_plus_r = r > 1e3 ? 1.0 / r : a + r;
  return blur_sigma_px / v * a_plus_r;
}

double EventMapRampLagS(double normal_speed_px_s, double ramp_s, double blur_sigma_px, double floor) {
  CHECK_GE(ramp_s, 0.0);
  CHECK_GE(blur_sigma_px, 0.0);
  const double v = std::abs(normal_speed_px_s);
  if (ramp_s == 0) return 0.0;
  CHECK(floor >= 0.0 && floor < 1.0) << floor;
  // v = 0: the limit, the band's weighted mean: (1 - f) R / 6 + f R / 2 over
  // (1 - f) / 2 + f.
  if (v == 0) return ramp_s * ((1 - floor) / 6 + floor / 2) / ((1 - floor) / 2 + floor);
  if (blur_sigma_px == 0) return 0.0;
  // I(u) = (1 + u / L) on [-L, 0], 0 elsewhere (u: px from the newest edge,
  // L = v ramp_s); (G * I)'(u) = [Phi((u + L) / s) - Phi(u / s)] / L -
  // phi(u / s) / s, positive at u = -L, negative at u = 0: bisect its root.
  const double L = v * ramp_s, s = blur_sigma_px;
  // With a floor f: I = f + (1 - f)(1 + u / L) on [-L, 0], a step f at -L.
  const auto g = [&](double u) {
    return (1 - floor) * (NormalCdf((u + L) / s) - NormalCdf(u / s)) +
           L / s * (floor * NormalPdf((u + L) / s) - NormalPdf(u / s));
  };
  double lo = -L, hi = 0.0;
  for (int i = 0; i < 100 && hi - lo > 1e-9 * L; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? lo : hi) = mid;
  }
  return -0.5 * (lo + hi) / v;
}

TimeSurfaceLagTable::TimeSurfaceLagTable(double decay_s, double blur_sigma_px)
    : decay_s_(decay_s), sigma_px_(blur_sigma_px), lag_s_(kSize) {
  const double l0 = std::log(kMinSpeed), dl = (std::log(kMaxSpeed) - l0) / (kSize - 1);
  for (int i = 0; i < kSize; ++i) lag_s_[i] = TimeSurfaceLagS(std::exp(l0 + i * dl), decay_s, blur_sigma_px);
}

double TimeSurfaceLagTable::LagS(double normal_speed_px_s) const {
  const double v = std::abs(normal_speed_px_s);
  if (!(v >= kMinSpeed && v <= kMaxSpeed)) return TimeSurfaceLagS(v, decay_s_, sigma_px_);
  const double l0 = std::log(kMinSpeed), dl = (std::log(kMaxSpeed) - l0) / (kSize - 1);
  const double x = (std::log(v) - l0) / dl;
  const int i = std::min(static_cast<int>(x), kSize - 2);
  const double w = x - i;
  return (1 - w) * lag_s_[i] + w * lag_s_[i + 1];
}

double BlurKernelSigmaPx(int kernel_size, double sigma) {
  if (kernel_size <= 1) return 0.0;
  const std::vector<float> k = GaussianKernel(kernel_size, sigma);
  const int c = kernel_size / 2;
  double var = 0, sum = 0;
  for (int i = 0; i < kernel_size; ++i) {
    var += static_cast<double>(k[i]) * (i - c) * (i - c);
    sum += k[i];
  }
  return std::sqrt(var / sum);
}

}  // namespace evtrack
