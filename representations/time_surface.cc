#include "representations/time_surface.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace evtrack {
namespace {

// Decays after which a pixel is exactly 0 (255 * exp(-24) ~ 1e-8).
constexpr double kCutoffDecays = 24.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

// exp(-a) for a in [0, 24], relative error < 3e-7, written so that GCC
// vectorises it (no libm call): exp(-a) = 2^z, z = -a log2(e) = i + f with
// i = round(z), |f| <= 1/2 (split in double, so that the argument's rounding
// does not grow with a), 2^f by its degree-6 Taylor series in w = f ln 2
// (remainder < 1.3e-7), 2^i by building the float's exponent bits.
inline float ExpNeg(double a) {
  const double z = a * -1.4426950408889634;  // <= 0
  const int i = -static_cast<int>(0.5 - z);  // round(z) for z <= 0
  const float w = static_cast<float>((z - static_cast<double>(i)) * 0.6931471805599453);
  float p = 1.f / 720.f;
  p = p * w + 1.f / 120.f;
  p = p * w + 1.f / 24.f;
  p = p * w + 1.f / 6.f;
  p = p * w + 0.5f;
  p = p * w + 1.f;
  p = p * w + 1.f;
  const int32_t bits = (i + 127) << 23;  // 2^i, i in [-35, 0]
  float scale;
  std::memcpy(&scale, &bits, sizeof(scale));
  return p * scale;
}

// First invalid key of `o` and why (key empty if valid).
void Validate(const TimeSurfaceOptions& o, std::string* key, std::string* why) {
  key->clear();
  PolarityMode p;
  if (!(std::isfinite(o.decay_s) && o.decay_s > 0 && o.decay_s <= 1000)) {
    *key = "decay_s";
    *why = "must be a positive number of seconds (<= 1000), got " + std::to_string(o.decay_s);
  } else if (!CheckBlurOptions(o.blur_kernel, o.blur_sigma, why)) {
    *key = why->rfind("blur_sigma", 0) == 0 ? "blur_sigma" : "blur_kernel";
  } else if (!ParsePolarityMode(o.polarity, &p)) {
    *key = "polarity";
    *why = "must be one of both, on, off; got '" + o.polarity + "'";
  } else if (o.median_filter != 0 && o.median_filter != 3 && o.median_filter != 5) {
    *key = "median_filter";
    *why = "must be 0 (off), 3 or 5, got " + std::to_string(o.median_filter);
  }
}

}  // namespace

void TimeSurfaceOptions::Read(YamlReader& r) {
  ReadFields(r, this);
  std::string key, why;
  Validate(*this, &key, &why);
  if (!key.empty()) r.Fail(key, why);
}

bool TimeSurfaceOptions::Check(std::string* why) const {
  std::string key, msg;
  Validate(*this, &key, &msg);
  if (key.empty()) return true;
  *why = KeyError("ts." + key, msg);
  return false;
}

TimeSurface::TimeSurface(const StereoRig& rig, CameraSide side, const TimeSurfaceOptions& options)
    : options_(options),
      rect_(rig, side),
      blur_(rect_.width(), rect_.height(), options.blur_kernel, options.blur_sigma) {
  std::string why;
  CHECK(options_.Check(&why)) << why;
  CHECK(ParsePolarityMode(options_.polarity, &polarity_));
  t_last_rel_.assign(static_cast<size_t>(rect_.width()) * rect_.height(), -kInf);
  positive_.resize(t_last_rel_.size());
}

std::unique_ptr<Representation> TimeSurface::Create(YamlReader* options, const StereoRig& rig,
                                                    CameraSide side) {
  TimeSurfaceOptions o;
  if (options) o.Read(*options);
  return std::make_unique<TimeSurface>(rig, side, o);
}

void TimeSurface::Reset() {
  std::fill(t_last_rel_.begin(), t_last_rel_.end(), -kInf);
  events_added_ = events_used_ = 0;
  has_origin_ = false;
}

int64_t TimeSurface::last_t_ns(int x, int y) const {
  const double rel = t_last_rel_[static_cast<size_t>(y) * rect_.width() + x];
  return std::isfinite(rel) ? t_origin_ns_ + static_cast<int64_t>(rel) : kNever;
}

void TimeSurface::AddEvents(const EventView& events) {
  events_added_ += events.size;
  if (events.size == 0) return;
  if (!has_origin_) {
    t_origin_ns_ = events.t_ns[0];
    has_origin_ = true;
  }
  double* t_last = t_last_rel_.data();
  const int64_t origin = t_origin_ns_;
  uint64_t used = 0;
  for (size_t i = 0; i < events.size; ++i) {
    if (!PolarityAccepted(polarity_, events.polarity[i])) continue;
    const int32_t idx = rect_.Index(events.x[i], events.y[i]);
    if (idx < 0) continue;
    t_last[idx] = static_cast<double>(events.t_ns[i] - origin);  // time-sorted input: the latest wins
    ++used;
  }
  events_used_ += used;
}

void TimeSurface::Positive(int64_t t_ns, float* out) const {
  const size_t n = t_last_rel_.size();
  const double* __restrict t_last = t_last_rel_.data();
  float* __restrict o = out;
  const double decay_ns = options_.decay_s * 1e9;
  const double t_rel = static_cast<double>(t_ns - t_origin_ns_);
  // Pixels with t_last <= t_min are exactly 0 (also catches -inf = never).
  const double t_min = t_rel - kCutoffDecays * decay_ns;
  const double inv_decay = 1.0 / decay_ns;
  const double cutoff = kCutoffDecays;
  for (size_t i = 0; i < n; ++i) {
    const double tl = t_last[i];
    // Decays elapsed, clamped to [0, cutoff] (an event after t_ns shows as 255).
    double a = (t_rel - tl) * inv_decay;
    a = a < 0.0 ? 0.0 : (a > cutoff ? cutoff : a);
    const float v = 255.f * ExpNeg(a);
    o[i] = tl > t_min ? v : 0.f;
  }
}

std::vector<float> TimeSurface::BuildPositive(int64_t t_ns) {
  std::vector<float> out(t_last_rel_.size());
  Positive(t_ns, out.data());
  return out;
}

std::shared_ptr<const TrackingImage> TimeSurface::BuildPositiveImage(int64_t t_ns) {
  return std::make_shared<const TrackingImage>(rect_.width(), rect_.height(), BuildPositive(t_ns),
                                               rect_.valid_mask(), t_ns, ImageKind::kPositive);
}

std::shared_ptr<const TrackingImage> TimeSurface::Build(int64_t t_ns) {
  Positive(t_ns, positive_.data());
  if (options_.median_filter > 0)
    MedianFilter(positive_.data(), rect_.width(), rect_.height(), options_.median_filter, positive_.data());
  std::vector<float> values(positive_.size());
  blur_.BlurNegative(positive_.data(), values.data());
  return std::make_shared<const TrackingImage>(rect_.width(), rect_.height(), std::move(values),
                                               rect_.valid_mask(), t_ns);
}

}  // namespace evtrack
