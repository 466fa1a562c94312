#include "core/sim/event_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evtrack {
namespace sim {

bool EventGeneratorOptions::Check(std::string* why) const {
  if (!(C_pos > 0.01) || !(C_neg > 0.01) || C_pos > 10 || C_neg > 10) {
    *why = "contrast thresholds C_pos, C_neg must be in (0.01, 10]";
    return false;
  }
  if (!(sigma_C >= 0) || sigma_C > 0.5 * std::min(C_pos, C_neg)) {
    *why = "sigma_C must be in [0, min(C_pos, C_neg) / 2]";
    return false;
  }
  if (refractory_us < 0) {
    *why = "refractory_us must be >= 0";
    return false;
  }
  if (!(noise_rate_hz >= 0) || noise_rate_hz > 1000) {
    *why = "noise_rate_hz must be in [0, 1000] (per pixel)";
    return false;
  }
  if (!(log_eps > 0) || log_eps > 1) {
    *why = "log_eps must be in (0, 1]";
    return false;
  }
  return true;
}

namespace {
double Uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}
// Box-Muller (portable: no dependence on the standard library's normal_distribution).
double Normal(std::mt19937_64& rng) {
  const double u1 = std::max(Uniform01(rng), 1e-300), u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
}
}  // namespace

EventGenerator::EventGenerator(int width, int height, const EventGeneratorOptions& o)
    : w_(width), h_(height), o_(o) {
  const size_t n = size_t(w_) * h_;
  ref_.assign(n, 0.0f);
  last_.assign(n, 0.0f);
  c_pos_.resize(n);
  c_neg_.resize(n);
  last_event_us_.assign(n, std::numeric_limits<int64_t>::min() / 2);
  std::mt19937_64 rng(MixSeedForThresholds(o.seed));
  for (size_t i = 0; i < n; ++i) {
    c_pos_[i] = static_cast<float>(std::max(0.01, o.C_pos + o.sigma_C * Normal(rng)));
    c_neg_[i] = static_cast<float>(std::max(0.01, o.C_neg + o.sigma_C * Normal(rng)));
  }
  noise_rng_.seed(o.seed ^ 0x6E6F697365ULL);
}

uint64_t EventGenerator::MixSeedForThresholds(uint64_t seed) {
  return seed * 0x9E3779B97F4A7C15ULL + 0x7468726573ULL;
}

double EventGenerator::NextNoiseGapUs() {
  const double rate_per_us = o_.noise_rate_hz * double(w_) * h_ * 1e-6;
  if (!(rate_per_us > 0)) return std::numeric_limits<double>::infinity();
  return -std::log(1.0 - Uniform01(noise_rng_)) / rate_per_us;
}

void EventGenerator::Init(const float* I, int64_t t_ns) {
  const size_t n = size_t(w_) * h_;
  const float eps = static_cast<float>(o_.log_eps);
  for (size_t i = 0; i < n; ++i) ref_[i] = last_[i] = FastLog(eps + I[i]);
  t_prev_ns_ = t_ns;
  next_noise_us_ = static_cast<double>(t_ns / 1000) + NextNoiseGapUs();
}

void EventGenerator::Step(const float* I, int64_t t_ns, EventStream* out) {
  const int64_t t0 = t_prev_ns_ / 1000, t1 = t_ns / 1000, dt = t1 - t0;
  buf_.clear();
  const float eps = static_cast<float>(o_.log_eps);
  const int64_t refr = o_.refractory_us;
  const size_t n = size_t(w_) * h_;
  for (size_t i = 0; i < n; ++i) {
    const float L = FastLog(eps + I[i]);
    const float Lp = last_[i];
    last_[i] = L;
    if (L == Lp) continue;
    float ref = ref_[i];
    const float inv = 1.0f / (L - Lp);
    if (L > Lp) {
      const float C = c_pos_[i];
      while (L - ref >= C) {
        ref += C;
        const float frac = std::clamp((ref - Lp) * inv, 0.0f, 1.0f);
        const int64_t t = t0 + std::clamp<int64_t>(std::llround(frac * dt), 1, dt);
        if (t - last_event_us_[i] >= refr) {
          buf_.push_back(Event{uint16_t(i % w_), uint16_t(i / w_), t, 1});
          last_event_us_[i] = t;
        }
      }
    } else {
      const float C = c_neg_[i];
      while (ref - L >= C) {
        ref -= C;
        const float frac = std::clamp((ref - Lp) * inv, 0.0f, 1.0f);
        const int64_t t = t0 + std::clamp<int64_t>(std::llround(frac * dt), 1, dt);
        if (t - last_event_us_[i] >= refr) {
          buf_.push_back(Event{uint16_t(i % w_), uint16_t(i / w_), t, 0});
          last_event_us_[i] = t;
        }
      }
    }
    ref_[i] = ref;
  }
  signal_events_ += buf_.size();
  while (next_noise_us_ <= static_cast<double>(t1)) {
    const int64_t t = std::clamp<int64_t>(static_cast<int64_t>(std::ceil(next_noise_us_)), t0 + 1, t1);
    const uint64_t r = noise_rng_();
    const size_t pix = static_cast<size_t>((r >> 1) % n);
    buf_.push_back(Event{uint16_t(pix % w_), uint16_t(pix / w_), t, uint8_t(r & 1)});
    ++noise_events_;
    next_noise_us_ += NextNoiseGapUs();
  }
  std::sort(buf_.begin(), buf_.end(), [](const Event& a, const Event& b) {
    if (a.t_ns != b.t_ns) return a.t_ns < b.t_ns;
    if (a.y != b.y) return a.y < b.y;
    if (a.x != b.x) return a.x < b.x;
    return a.polarity < b.polarity;
  });
  // buf_ holds microseconds in t_ns until here.
  for (const Event& e : buf_) out->Append(e.x, e.y, e.t_ns * 1000, e.polarity);
  t_prev_ns_ = t_ns;
}

}  // namespace sim
}  // namespace evtrack
