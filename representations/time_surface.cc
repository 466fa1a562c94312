#include "representations/time_surface.h"

#include <glog/logging.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

namespace evtrack {
namespace {

// Decays after which a pixel is exactly 0 (255 * exp(-24) ~ 1e-8).
constexpr double kCutoffDecays = 24.0;
// An event this many ticks after the origin moves the origin (time_surface.h).
constexpr int64_t kRebaseTicks = int64_t{1} << 30;
// Stored ticks are >= -kOldestTicks after a rebase; the cutoff (24 decays)
// is < kOldestTicks ticks, so a wrapped int32 difference of a pixel younger
// than the cutoff is exact.
constexpr int64_t kOldestTicks = kRebaseTicks - 1;

// 2^z for z in [-24 log2(e), 0] (exp(-a), a in [0, 24]), relative error
// < 3e-7, written so that GCC vectorises it (no libm call): z = i + f with
// i = round(z), |f| <= 1/2 (split in double, so that the argument's
// rounding does not grow with a), 2^f by its degree-6 Taylor series in
// w = f ln 2 (remainder < 1.3e-7), 2^i by building the float's exponent
// bits.
inline float Exp2Inline(double z) {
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
constexpr double kMinusLog2E = -1.4426950408889634;

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define EVTRACK_TS_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define EVTRACK_TS_CLONES
#endif

// Positive TS values of n pixels: 255 exp(-(t_rel - t_last) / decay), 0 for
// pixels at or before t_min (the cutoff; also kNeverTick = INT32_MIN); an
// event after t shows as 255. Ticks are int32 (time_surface.h): the
// difference is taken with wrap-around, exact for every pixel after t_min
// (there it is <= max_dt, the cutoff in ticks; clamped to [0, max_dt] so
// that the other lanes stay in the exp's range too), and converted to double
// exactly; z_per_tick = -log2(e) / decay in ticks. Built for the baseline,
// AVX2 and AVX-512, picked at run time; the same bits each way (no FMA
// contraction).
EVTRACK_TS_CLONES
void PositiveRow(const int32_t* __restrict t_last, float* __restrict o, size_t n, int32_t t_rel,
                 int32_t t_min, int32_t max_dt, double z_per_tick) {
  const uint32_t t_rel_u = static_cast<uint32_t>(t_rel);
  for (size_t i = 0; i < n; ++i) {
    const int32_t tl = t_last[i];
    int32_t dt = static_cast<int32_t>(t_rel_u - static_cast<uint32_t>(tl));
    dt = dt < 0 ? 0 : (dt > max_dt ? max_dt : dt);
    const float v = 255.f * Exp2Inline(static_cast<double>(dt) * z_per_tick);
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
    *why = "must be " + LagCompensationNames() + "; got '" + o.lag_compensation + "'";
  }
}

}  // namespace

float TimeSurfaceExpNeg(double a) { return Exp2Inline(a * kMinusLog2E); }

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
  // The cutoff in ticks must stay below kOldestTicks: 1 ns ticks up to
  // 24 decay = 2^30 - 2 ns (decay ~44.7 ms).
  const double cutoff_ns = kCutoffDecays * options_.decay_s * 1e9;
  tick_ns_ = std::max<int64_t>(1, static_cast<int64_t>(std::ceil(cutoff_ns / (kOldestTicks - 1))));
  CHECK_LT(cutoff_ns / tick_ns_, static_cast<double>(kOldestTicks));
  t_last_ticks_.assign(static_cast<size_t>(rect_.width()) * rect_.height(), kNeverTick);
  positive_.resize(t_last_ticks_.size());
}

double TimeSurface::ExpectedLagS(double normal_speed_px_s) const {
  if (LagCompensationOffsetFree(lag_compensation_))
    return OffsetFreeLagS(normal_speed_px_s, options_.decay_s);
  return lag_table_->LagS(normal_speed_px_s);
}

std::unique_ptr<Representation> TimeSurface::Create(YamlReader* options, const StereoRig& rig,
                                                    CameraSide side) {
  TimeSurfaceOptions o;
  if (options) o.Read(*options);
  return std::make_unique<TimeSurface>(rig, side, o);
}

void TimeSurface::Reset() {
  std::fill(t_last_ticks_.begin(), t_last_ticks_.end(), kNeverTick);
  events_added_ = events_used_ = 0;
  has_origin_ = false;
}

bool TimeSurface::NewestEventNear(double u, double v, int64_t t_ns, double* x_px, double* y_px,
                                  double* age_s) const {
  if (!(u > -1 && v > -1 && u < rect_.width() && v < rect_.height())) return false;
  const int xc = static_cast<int>(std::floor(u)), yc = static_cast<int>(std::floor(v));
  // The newest pixel is the largest tick (kNeverTick is the smallest); then
  // whether it holds an event at t_ns.
  int32_t best = kNeverTick;
  int bx = -1, by = -1;
  for (int y = std::max(0, yc - 1); y <= std::min(rect_.height() - 1, yc + 2); ++y) {
    const int32_t* row = t_last_ticks_.data() + static_cast<size_t>(y) * rect_.width();
    for (int x = std::max(0, xc - 1); x <= std::min(rect_.width() - 1, xc + 2); ++x)
      if (row[x] > best) {
        best = row[x];
        bx = x;
        by = y;
      }
  }
  if (best == kNeverTick) return false;
  const double age = 1e-9 * static_cast<double>(t_ns - (t_origin_ns_ + best * tick_ns_));
  if (age < 0 || age > options_.decay_s * kOffsetFreeMaxAgeDecays) return false;
  *age_s = age;
  *x_px = bx;
  *y_px = by;
  return true;
}

int64_t TimeSurface::last_t_ns(int x, int y) const {
  const int32_t tl = t_last_ticks_[static_cast<size_t>(y) * rect_.width() + x];
  return tl == kNeverTick ? kNever : t_origin_ns_ + tl * tick_ns_;
}

void TimeSurface::Rebase(int64_t rel) {
  // Pixels that end up more than kOldestTicks before the new origin are
  // forgotten; kNeverTick stays (it is below every threshold).
  const int64_t shift = rel;
  for (int32_t& tl : t_last_ticks_) {
    const int64_t v = static_cast<int64_t>(tl) - shift;
    tl = v < -kOldestTicks ? kNeverTick : static_cast<int32_t>(v);
  }
  t_origin_ns_ += shift * tick_ns_;
}

void TimeSurface::AddEvents(const EventView& events) {
  events_added_ += events.size;
  if (events.size == 0) return;
  if (!has_origin_) {
    t_origin_ns_ = events.t_ns[0];
    has_origin_ = true;
  }
  int32_t* t_last = t_last_ticks_.data();
  const int64_t tick = tick_ns_;
  uint64_t used = 0;
  for (size_t i = 0; i < events.size; ++i) {
    if (!PolarityAccepted(polarity_, events.polarity[i])) continue;
    const int32_t idx = rect_.Index(events.x[i], events.y[i]);
    if (idx < 0) continue;
    int64_t rel = events.t_ns[i] - t_origin_ns_;
    if (tick != 1) rel = rel >= 0 ? rel / tick : -((-rel + tick - 1) / tick);  // floor
    if (rel > kRebaseTicks) {
      Rebase(rel);
      rel = 0;
    }
    // Time-sorted input: the latest wins. (An event more than kOldestTicks
    // before the origin breaks that contract; it is kept at the oldest tick.)
    t_last[idx] = static_cast<int32_t>(std::max(rel, -kOldestTicks));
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
  const double decay_ticks = options_.decay_s * 1e9 / tick_ns_;
  // The query in ticks (floored), below every stored tick if it is before
  // them all (so that the wrapped differences stay exact; such pixels show
  // as 255 either way).
  const int64_t d = t_ns - t_origin_ns_;
  int64_t t_rel = d >= 0 ? d / tick_ns_ : -((-d + tick_ns_ - 1) / tick_ns_);
  t_rel = std::max(t_rel, -kRebaseTicks);
  // Pixels with t_last <= t_min are exactly 0 (also kNeverTick).
  const double cutoff_ticks = kCutoffDecays * decay_ticks;  // < kOldestTicks
  const double t_min_d = std::floor(static_cast<double>(t_rel) - cutoff_ticks);
  const int32_t t_min = static_cast<int32_t>(
      std::min<double>(std::max<double>(t_min_d, INT32_MIN), static_cast<double>(INT32_MAX)));
  PositiveRow(t_last_ticks_.data() + y0 * w, out, rows * w,
              static_cast<int32_t>(static_cast<uint32_t>(t_rel)), t_min, static_cast<int32_t>(cutoff_ticks),
              kMinusLog2E / decay_ticks);
}

std::shared_ptr<TrackingImage> TimeSurface::OutputImage(int64_t t_ns, float** values) {
  for (std::shared_ptr<TrackingImage>& img : pool_) {
    if (img.use_count() == 1) {
      // Pairs with the release of the last other owner: its reads of the
      // old values happen before the writes that follow.
      std::atomic_thread_fence(std::memory_order_acquire);
      *values = img->RecycleValues(t_ns);
      return img;
    }
  }
  auto img = std::make_shared<TrackingImage>(
      rect_.width(), rect_.height(), std::vector<float>(t_last_ticks_.size()), rect_.valid_mask(), t_ns);
  // A few images in flight at once (the frame being tracked, the previous
  // one, a snapshot); beyond that, images are not pooled.
  if (pool_.size() < 4) pool_.push_back(img);
  *values = img->RecycleValues(t_ns);
  return img;
}

std::vector<float> TimeSurface::BuildPositive(int64_t t_ns) {
  std::vector<float> out(t_last_ticks_.size());
  Positive(t_ns, out.data());
  return out;
}

std::shared_ptr<const TrackingImage> TimeSurface::BuildPositiveImage(int64_t t_ns) {
  return std::make_shared<const TrackingImage>(rect_.width(), rect_.height(), BuildPositive(t_ns),
                                               rect_.valid_mask(), t_ns, ImageKind::kPositive);
}

std::shared_ptr<const TrackingImage> TimeSurface::Build(int64_t t_ns) {
  float* values = nullptr;
  std::shared_ptr<TrackingImage> img = OutputImage(t_ns, &values);
  const size_t n = t_last_ticks_.size();
  const bool offset_free = LagCompensationOffsetFree(lag_compensation_);
  if (options_.quantize_8bit) {
    Positive(t_ns, positive_.data());
    for (float& v : positive_) v = std::min(255.f, std::max(0.f, std::nearbyint(v)));
    if (options_.median_filter > 0)
      MedianFilter(positive_.data(), rect_.width(), rect_.height(), options_.median_filter, positive_.data());
    blur_.BlurNegative(positive_.data(), values);
    RoundNegativeTo8Bit(values, n);  // the negative of the 8-bit blurred image
  } else if (options_.median_filter > 0) {
    Positive(t_ns, positive_.data());
    MedianFilter(positive_.data(), rect_.width(), rect_.height(), options_.median_filter, positive_.data());
    blur_.BlurNegative(positive_.data(), values);
  } else {
    // One pass: each row decayed into scratch (offset_free: into positive_,
    // kept for the pass below), blurred into the ring, negated out.
    float* keep = offset_free ? positive_.data() : nullptr;
    const size_t w = rect_.width();
    blur_.BlurNegativeRows(
        [this, t_ns, keep, w](int y, float* scratch) {
          float* row = keep ? keep + y * w : scratch;
          PositiveRows(t_ns, y, 1, row);
          return row;
        },
        values);
  }
  // positive_ holds the image that was blurred (after the 8-bit rounding and
  // the median filter where set).
  if (offset_free) OffsetFreeNegative(positive_.data(), n, kOffsetFreeMinValue, values);
  return img;
}

}  // namespace evtrack
