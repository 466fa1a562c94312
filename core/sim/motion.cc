#include "core/sim/motion.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/sim/texture.h"

namespace evtrack {
namespace sim {

bool ParseMotionKind(const std::string& name, MotionKind* kind) {
  if (name == "planar")
    *kind = MotionKind::kPlanar;
  else if (name == "6dof")
    *kind = MotionKind::kSixDof;
  else if (name == "hover")
    *kind = MotionKind::kHover;
  else
    return false;
  return true;
}

const char* MotionKindName(MotionKind kind) {
  switch (kind) {
    case MotionKind::kPlanar:
      return "planar";
    case MotionKind::kSixDof:
      return "6dof";
    case MotionKind::kHover:
      return "hover";
  }
  return "?";
}

namespace {

constexpr double kDeg = M_PI / 180.0;

// a * sin(w t + phi) + 0.25 a * sin(2.3 w t + psi), |value| <= 1.25 a.
struct Wave {
  double a = 0, w = 0, phi = 0, psi = 0;
  double At(double t) const { return a * std::sin(w * t + phi) + 0.25 * a * std::sin(2.3 * w * t + psi); }
};

Wave MakeWave(std::mt19937_64& rng, double amplitude, double period_s) {
  const double u1 = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  const double u2 = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return Wave{amplitude / 1.25, 2 * M_PI / period_s, 2 * M_PI * u1, 2 * M_PI * u2};
}

class WaveMotion : public Motion {
 public:
  WaveMotion(uint64_t seed, const double (&amp)[6], const double (&period)[6]) {
    std::mt19937_64 rng(seed);
    for (int i = 0; i < 6; ++i) w_[i] = MakeWave(rng, amp[i], period[i]);
  }
  Eigen::Vector3d Position(double t) const override { return {w_[0].At(t), w_[1].At(t), w_[2].At(t)}; }
  Eigen::Vector3d Rpy(double t) const override { return {w_[3].At(t), w_[4].At(t), w_[5].At(t)}; }

 private:
  Wave w_[6];
};

// Integral of the speed profile: 1 before a, cosine ramp to 0 over [a, a+r],
// 0 until b, cosine ramp back to 1 over [b, b+r], then 1.
double Progress(double t, const HoverTiming& h) {
  const double a = h.hover_start_s, r = h.ramp_s, b = h.hover_end_s;
  auto down = [&](double x) {
    return 0.5 * x + 0.5 * r / M_PI * std::sin(M_PI * x / r);
  };  // int of 0.5(1+cos)
  auto up = [&](double x) { return 0.5 * x - 0.5 * r / M_PI * std::sin(M_PI * x / r); };
  if (t <= a) return t;
  if (t <= a + r) return a + down(t - a);
  const double s_stop = a + down(r);
  if (t <= b) return s_stop;
  if (t <= b + r) return s_stop + up(t - b);
  return s_stop + up(r) + (t - b - r);
}

class HoverMotion : public Motion {
 public:
  HoverMotion(uint64_t seed, const HoverTiming& h) : h_(h) {
    const double amp[6] = {0.45, 0.3, 0.18, 12 * kDeg, 12 * kDeg, 15 * kDeg};
    const double per[6] = {3.3, 2.7, 3.9, 4.1, 3.1, 3.6};
    base_ = std::make_unique<WaveMotion>(seed, amp, per);
    std::mt19937_64 rng(MixSeed(seed, 5));
    const double jamp[6] = {0.0015, 0.0015, 0.0015, 0.1 * kDeg, 0.1 * kDeg, 0.1 * kDeg};
    for (int i = 0; i < 6; ++i) {
      const double f1 = 1.5 + 1.5 * (static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0));
      jitter_[i] = MakeWave(rng, jamp[i], 1.0 / f1);
    }
  }
  Eigen::Vector3d Position(double t) const override {
    return base_->Position(Progress(t, h_)) +
           Eigen::Vector3d(jitter_[0].At(t), jitter_[1].At(t), jitter_[2].At(t));
  }
  Eigen::Vector3d Rpy(double t) const override {
    return base_->Rpy(Progress(t, h_)) +
           Eigen::Vector3d(jitter_[3].At(t), jitter_[4].At(t), jitter_[5].At(t));
  }

 private:
  HoverTiming h_;
  std::unique_ptr<WaveMotion> base_;
  Wave jitter_[6];
};

}  // namespace

HoverTiming HoverTimingForDuration(double d) {
  HoverTiming h;
  if (d >= 5.0) return h;
  const double r = std::min(0.3, 0.1 * d);
  const double hover = std::min(2.0, std::max(0.4 * d, d - 2 * r - 0.8));
  const double m = (d - hover - 2 * r) / 2;
  h.hover_start_s = m;
  h.ramp_s = r;
  h.hover_end_s = m + r + hover;
  return h;
}

std::unique_ptr<Motion> MakeMotion(MotionKind kind, uint64_t seed, double wall_z, const HoverTiming& hover) {
  (void)wall_z;  // amplitudes are chosen for walls at 2-3 m
  switch (kind) {
    case MotionKind::kPlanar: {
      const double amp[6] = {0.45, 0.32, 0.0, 1.5 * kDeg, 1.5 * kDeg, 2.0 * kDeg};
      const double per[6] = {7.0, 5.3, 1.0, 6.1, 5.7, 7.3};
      return std::make_unique<WaveMotion>(seed, amp, per);
    }
    case MotionKind::kSixDof: {
      const double amp[6] = {0.55, 0.38, 0.25, 15 * kDeg, 15 * kDeg, 20 * kDeg};
      const double per[6] = {3.3, 2.7, 3.9, 4.1, 3.1, 3.6};
      return std::make_unique<WaveMotion>(seed, amp, per);
    }
    case MotionKind::kHover:
      return std::make_unique<HoverMotion>(seed, hover);
  }
  return nullptr;
}

}  // namespace sim
}  // namespace evtrack
