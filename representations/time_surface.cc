#include "representations/time_surface.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>

namespace evtrack {
namespace {

// Decays after which a pixel is exactly 0 (255 * exp(-24) ~ 1e-8).
constexpr double kCutoffDecays = 24.0;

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
  r.Get("decay_s", &decay_s);
  r.Get("blur_kernel", &blur_kernel);
  r.Get("blur_sigma", &blur_sigma);
  r.Get("polarity", &polarity);
  r.Get("median_filter", &median_filter);
  r.Finish();
  std::string key, why;
  Validate(*this, &key, &why);
  if (!key.empty()) r.Fail(key, why);
}

bool TimeSurfaceOptions::Check(std::string* why) const {
  std::string key, msg;
  Validate(*this, &key, &msg);
  if (key.empty()) return true;
  *why = "time surface: '" + key + "' " + msg;
  return false;
}

TimeSurface::TimeSurface(const StereoRig& rig, CameraSide side, const TimeSurfaceOptions& options)
    : options_(options),
      rect_(rig, side),
      blur_(rect_.width(), rect_.height(), options.blur_kernel, options.blur_sigma) {
  std::string why;
  CHECK(options_.Check(&why)) << why;
  CHECK(ParsePolarityMode(options_.polarity, &polarity_));
  t_last_.assign(static_cast<size_t>(rect_.width()) * rect_.height(), kNever);
  positive_.resize(t_last_.size());
}

std::unique_ptr<Representation> TimeSurface::Create(YamlReader* options, const StereoRig& rig, CameraSide side) {
  TimeSurfaceOptions o;
  if (options) o.Read(*options);
  return std::make_unique<TimeSurface>(rig, side, o);
}

void TimeSurface::Reset() {
  std::fill(t_last_.begin(), t_last_.end(), kNever);
  events_added_ = events_used_ = 0;
}

void TimeSurface::AddEvents(const EventView& events) {
  events_added_ += events.size;
  int64_t* t_last = t_last_.data();
  uint64_t used = 0;
  for (size_t i = 0; i < events.size; ++i) {
    if (!PolarityAccepted(polarity_, events.polarity[i])) continue;
    const int32_t idx = rect_.Index(events.x[i], events.y[i]);
    if (idx < 0) continue;
    t_last[idx] = events.t_ns[i];  // time-sorted input: the latest wins
    ++used;
  }
  events_used_ += used;
}

void TimeSurface::Positive(int64_t t_ns, float* out) const {
  const size_t n = t_last_.size();
  const int64_t* t_last = t_last_.data();
  const double decay_ns = options_.decay_s * 1e9;
  const int64_t cutoff_ns = static_cast<int64_t>(kCutoffDecays * decay_ns);
  // Pixels with t_last <= t_min are 0 (this also catches kNever without
  // overflowing t_ns - t_last).
  const int64_t t_min = t_ns - cutoff_ns;
  const float neg_inv_decay = static_cast<float>(-1.0 / decay_ns);
  for (size_t i = 0; i < n; ++i) {
    const int64_t tl = t_last[i];
    float v = 0.f;
    if (tl > t_min) {
      const int64_t dt = std::max<int64_t>(t_ns - tl, 0);
      v = 255.f * std::exp(static_cast<float>(dt) * neg_inv_decay);
    }
    out[i] = v;
  }
}

std::vector<float> TimeSurface::BuildPositive(int64_t t_ns) {
  std::vector<float> out(t_last_.size());
  Positive(t_ns, out.data());
  return out;
}

std::shared_ptr<const TrackingImage> TimeSurface::Build(int64_t t_ns) {
  Positive(t_ns, positive_.data());
  if (options_.median_filter > 0)
    MedianFilter(positive_.data(), rect_.width(), rect_.height(), options_.median_filter, positive_.data());
  std::vector<float> values(positive_.size());
  blur_.BlurNegative(positive_.data(), values.data());
  return std::make_shared<const TrackingImage>(rect_.width(), rect_.height(), std::move(values), rect_.valid_mask(),
                                               t_ns);
}

}  // namespace evtrack
