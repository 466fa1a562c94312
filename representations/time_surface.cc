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
inline float ExpNegInline(double a) {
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

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define EVTRACK_TS_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define EVTRACK_TS_CLONES
#endif

// Positive TS values of n pixels: 255 exp(-(t_rel - t_last) / decay), 0 for
// pixels older than the cutoff (also -inf = never); an event after t shows
// as 255. Built for the baseline and for AVX2, picked at run time; the same
// bits either way (no FMA contraction).
EVTRACK_TS_CLONES
void PositiveRow(const double* __restrict t_last, float* __restrict o, size_t n, double t_rel, double t_min,
                 double inv_decay) {
  const double cutoff = kCutoffDecays;
  for (size_t i = 0; i < n; ++i) {
    const double tl = t_last[i];
    double a = (t_rel - tl) * inv_decay;
    a = a < 0.0 ? 0.0 : (a > cutoff ? cutoff : a);
    const float v = 255.f * ExpNegInline(a);
    o[i] = tl > t_min ? v : 0.f;
  }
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
  } else if (LagCompensation l; !ParseLagCompensation(o.lag_compensation, &l)) {
    *key = "lag_compensation";
    *why = "must be none, predict, warp or warp_point; got '" + o.lag_compensation + "'";
  }
}

}  // namespace

float TimeSurfaceExpNeg(double a) { return ExpNegInline(a); }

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
  CHECK(ParseLagCompensation(options_.lag_compensation, &lag_compensation_));
  lag_table_ = std::make_unique<TimeSurfaceLagTable>(
      options_.decay_s, BlurKernelSigmaPx(options_.blur_kernel, options_.blur_sigma));
  t_last_rel_.assign(static_cast<size_t>(rect_.width()) * rect_.height(), -kInf);
  positive_.resize(t_last_rel_.size());
}

double TimeSurface::ExpectedLagS(double normal_speed_px_s) const {
  return lag_table_->LagS(normal_speed_px_s);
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
  const int w = rect_.width(), h = rect_.height();
  for (int y = 0; y < h; ++y) PositiveRows(t_ns, y, 1, out + static_cast<size_t>(y) * w);
}

void TimeSurface::PositiveRows(int64_t t_ns, int y0, int rows, float* out) const {
  const size_t w = rect_.width();
  const double decay_ns = options_.decay_s * 1e9;
  const double t_rel = static_cast<double>(t_ns - t_origin_ns_);
  // Pixels with t_last <= t_min are exactly 0 (also catches -inf = never).
  const double t_min = t_rel - kCutoffDecays * decay_ns;
  PositiveRow(t_last_rel_.data() + y0 * w, out, rows * w, t_rel, t_min, 1.0 / decay_ns);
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
  std::vector<float> values(t_last_rel_.size());
  if (options_.quantize_8bit) {
    Positive(t_ns, positive_.data());
    for (float& v : positive_) v = std::min(255.f, std::max(0.f, std::nearbyint(v)));
    if (options_.median_filter > 0)
      MedianFilter(positive_.data(), rect_.width(), rect_.height(), options_.median_filter, positive_.data());
    blur_.BlurNegative(positive_.data(), values.data());
    RoundNegativeTo8Bit(values.data(), values.size());  // the negative of the 8-bit blurred image
  } else if (options_.median_filter > 0) {
    Positive(t_ns, positive_.data());
    MedianFilter(positive_.data(), rect_.width(), rect_.height(), options_.median_filter, positive_.data());
    blur_.BlurNegative(positive_.data(), values.data());
  } else {
    // One pass: each row decayed into scratch, blurred into the ring, negated out.
    blur_.BlurNegativeRows(
        [this, t_ns](int y, float* scratch) {
          PositiveRows(t_ns, y, 1, scratch);
          return scratch;
        },
        values.data());
  }
  return std::make_shared<const TrackingImage>(rect_.width(), rect_.height(), std::move(values),
                                               rect_.valid_mask(), t_ns);
}

}  // namespace evtrack
