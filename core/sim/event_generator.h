#pragma once
// ESIM-style event generation (Rebecq et al., CoRL 2018) for one camera.
//
// Per pixel: log intensity L = log(log_eps + I), I in [0, 1]. Each pixel keeps
// a reference level; whenever L moves by its contrast threshold (C+ up, C- down)
// from the reference, an event fires, the reference moves by one threshold, and
// the event time is interpolated linearly between the two rendered samples
// (rounded to whole microseconds, strictly after the previous sample). The
// thresholds are fixed per pixel: C ~ N(C_nominal, sigma_C) (clamped to >= 0.01).
// A pixel does not fire again within refractory_us of its last event (the
// reference still moves). Background noise: an independent Poisson process per
// pixel at noise_rate_hz, random polarity, not affecting the reference.
// Randomness comes only from `seed` (thresholds and noise use separate streams).
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/events.h"

namespace evtrack {
namespace sim {

struct EventGeneratorOptions {
  double C_pos = 0.5;
  double C_neg = 0.5;
  double sigma_C = 0.03;
  int64_t refractory_us = 50;
  double noise_rate_hz = 0.4;  // per pixel (DAVIS346-like background activity)
  double log_eps = 1e-3;
  uint64_t seed = 1;
  bool Check(std::string* why) const;
};

class EventGenerator {
 public:
  EventGenerator(int width, int height, const EventGeneratorOptions& options);
  // First frame: sets the reference levels (no events). t_ns must be a whole microsecond.
  void Init(const float* intensity, int64_t t_ns);
  // Next frame at t_ns > previous: appends every event in (t_prev, t_ns] to
  // *out, sorted by (t, y, x, polarity).
  void Step(const float* intensity, int64_t t_ns, EventStream* out);
  int64_t t_ns() const { return t_prev_ns_; }
  uint64_t noise_events() const { return noise_events_; }
  uint64_t signal_events() const { return signal_events_; }
  // Per-pixel thresholds (for tests).
  float C_pos(int i) const { return c_pos_[i]; }
  float C_neg(int i) const { return c_neg_[i]; }

 private:
  int w_, h_;
  EventGeneratorOptions o_;
  std::vector<float> ref_, last_, c_pos_, c_neg_;
  std::vector<int64_t> last_event_us_;
  std::vector<Event> buf_;
  int64_t t_prev_ns_ = 0;
  std::mt19937_64 noise_rng_;
  double next_noise_us_ = 0;
  uint64_t noise_events_ = 0, signal_events_ = 0;
  double NextNoiseGapUs();
  static uint64_t MixSeedForThresholds(uint64_t seed);
};

// log(x) for normal floats x > 0, absolute error < 1e-6 (a few float operations).
inline float FastLog(float x) {
  uint32_t b;
  std::memcpy(&b, &x, 4);
  int e = static_cast<int>((b >> 23) & 255) - 127;
  b = (b & 0x7FFFFFu) | 0x3F800000u;
  float m;
  std::memcpy(&m, &b, 4);  // m in [1, 2)
  if (m > 1.41421356f) {   // m in [0.707, 1.414): |s| <= 0.172
    m *= 0.5f;
    e += 1;
  }
  const float s = (m - 1.0f) / (m + 1.0f), s2 = s * s;
  const float ln_m = 2.0f * s * (1.0f + s2 * (1.0f / 3 + s2 * (1.0f / 5 + s2 * (1.0f / 7))));
  return ln_m + 0.69314718f * static_cast<float>(e);
}

}  // namespace sim
}  // namespace evtrack
