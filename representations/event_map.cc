#include "representations/event_map.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

namespace evtrack {
namespace {

void Validate(const EventMapOptions& o, std::string* key, std::string* why) {
  key->clear();
  PolarityMode p;
  if (o.num_events < 1 || o.num_events > 100000000) {
    *key = "num_events";
    *why = "must be in 1..100000000, got " + std::to_string(o.num_events);
  } else if (!CheckBlurOptions(o.blur_kernel, o.blur_sigma, why)) {
    *key = why->rfind("blur_sigma", 0) == 0 ? "blur_sigma" : "blur_kernel";
  } else if (!ParsePolarityMode(o.polarity, &p)) {
    *key = "polarity";
    *why = "must be one of both, on, off; got '" + o.polarity + "'";
  } else if (o.stamp != "frame" && o.stamp != "window_middle") {
    *key = "stamp";
    *why = "must be frame or window_middle, got '" + o.stamp + "'";
  } else if (o.trigger != "rate" && o.trigger != "every_n") {
    *key = "trigger";
    *why = "must be rate or every_n, got '" + o.trigger + "'";
  } else if (o.profile != "flat" && o.profile != "age_ramp" && o.profile != "rank_ramp") {
    *key = "profile";
    *why = "must be flat, age_ramp or rank_ramp, got '" + o.profile + "'";
  } else if (!(o.ramp_floor >= 0.0 && o.ramp_floor < 1.0)) {
    *key = "ramp_floor";
    *why = "must be in [0, 1), got " + std::to_string(o.ramp_floor);
  } else if (o.ramp_floor != 0.0 && o.profile == "flat") {
    *key = "ramp_floor";
    *why = "is the floor of a ramp profile (age_ramp, rank_ramp); profile: flat has none, got " +
           std::to_string(o.ramp_floor);
  } else if (LagCompensation l; !ParseLagCompensation(o.lag_compensation, &l)) {
    *key = "lag_compensation";
    *why = "must be one of " + LagCompensationNames() + "; got '" + o.lag_compensation + "'";
  } else if (LagCompensationOffsetFree(l) && o.profile == "flat") {
    *key = "lag_compensation";
    *why = "'" + o.lag_compensation +
           "' needs profile: age_ramp or rank_ramp; with profile: flat every pixel with an event is 255, "
           "so there is no trail to keep unblurred (no minimum at all)";
  } else if (l != LagCompensation::kNone && l != LagCompensation::kOffsetFree && o.stamp != "frame") {
    *key = "lag_compensation";
    *why = "'" + o.lag_compensation +
           "' keeps the pose at the frame time and needs stamp: frame (stamp: window_middle re-stamps it)";
  } else if (o.every_n_check != "event" && o.every_n_check != "tracking_rate") {
    *key = "every_n_check";
    *why = "must be event or tracking_rate, got '" + o.every_n_check + "'";
  }
}

}  // namespace

void EventMapOptions::Read(YamlReader& r) {
  ReadFields(r, this);
  std::string key, why;
  Validate(*this, &key, &why);
  if (!key.empty()) r.Fail(key, why);
}

bool EventMapOptions::Check(std::string* why) const {
  std::string key, msg;
  Validate(*this, &key, &msg);
  if (key.empty()) return true;
  *why = KeyError("em." + key, msg);
  return false;
}

EventMap::EventMap(const StereoRig& rig, CameraSide side, const EventMapOptions& options)
    : options_(options),
      rect_(rig, side),
      blur_(rect_.width(), rect_.height(), options.blur_kernel, options.blur_sigma) {
  std::string why;
  CHECK(options_.Check(&why)) << why;
  CHECK(ParsePolarityMode(options_.polarity, &polarity_));
  stamp_middle_ = options_.stamp == "window_middle";
  profile_ = options_.profile == "age_ramp"    ? Profile::kAgeRamp
             : options_.profile == "rank_ramp" ? Profile::kRankRamp
                                               : Profile::kFlat;
  blur_sigma_px_ = BlurKernelSigmaPx(options_.blur_kernel, options_.blur_sigma);
  CHECK(ParseLagCompensation(options_.lag_compensation, &lag_compensation_));
  ring_idx_.resize(options_.num_events);
  ring_t_.resize(options_.num_events);
  positive_.resize(static_cast<size_t>(rect_.width()) * rect_.height());
}

std::unique_ptr<Representation> EventMap::Create(YamlReader* options, const StereoRig& rig, CameraSide side) {
  EventMapOptions o;
  if (options) o.Read(*options);
  return std::make_unique<EventMap>(rig, side, o);
}

void EventMap::Reset() {
  head_ = count_ = 0;
  events_added_ = since_build_ = 0;
}

void EventMap::AddEvents(const EventView& events) {
  events_added_ += events.size;
  const size_t cap = ring_idx_.size();
  for (size_t i = 0; i < events.size; ++i) {
    if (!PolarityAccepted(polarity_, events.polarity[i])) continue;
    const int32_t idx = rect_.Index(events.x[i], events.y[i]);
    if (idx < 0) continue;
    ring_idx_[head_] = idx;
    ring_t_[head_] = events.t_ns[i];
    head_ = head_ + 1 == cap ? 0 : head_ + 1;
    if (count_ < cap) ++count_;
    ++since_build_;
  }
}

int64_t EventMap::Positive(int64_t t_ns, float* out, Window* window) const {
  std::fill(out, out + positive_.size(), 0.f);
  const size_t cap = ring_idx_.size();
  // The window: the entries with t <= t_ns (skip those fed early), newest
  // first from head_ - 1 back.
  Window w;
  size_t first = 0;  // k of the newest entry in the window
  for (size_t k = 0; k < count_; ++k) {
    const int64_t t = ring_t_[(head_ + cap - 1 - k) % cap];
    if (t > t_ns) continue;
    if (w.n == 0) {
      w.t_newest = t;
      first = k;
    }
    w.t_oldest = t;
    ++w.n;
  }
  if (window != nullptr) *window = w;
  const int64_t middle = w.n > 0 ? w.t_oldest + (w.t_newest - w.t_oldest) / 2 : t_ns;
  // The ramps: r = 1 at the newest event down to 1 / n one step after the
  // ramp's zero (t_0 or rank n), the value 255 (f + (1 - f) r). A pixel
  // keeps its newest event's value: the walk is newest first, so the first
  // value it gets. flat: f = 1, every pixel 255.
  const double span_s = w.n > 1 ? 1e-9 * static_cast<double>(w.t_newest - w.t_oldest) : 0.0;
  const double t0_s = -span_s * static_cast<double>(w.n) / static_cast<double>(std::max<size_t>(1, w.n - 1));
  const double floor = profile_ == Profile::kFlat ? 1.0 : options_.ramp_floor;
  size_t rank = 0;
  for (size_t k = first; k < count_ && rank < w.n; ++k) {
    const size_t j = (head_ + cap - 1 - k) % cap;
    const int64_t t = ring_t_[j];
    if (t > t_ns) continue;
    float& px = out[ring_idx_[j]];
    if (px == 0.f) {
      double r = 1.0;  // flat; one event, or all at one stamp: no ramp
      if (profile_ == Profile::kRankRamp) {
        r = static_cast<double>(w.n - rank) / static_cast<double>(w.n);
      } else if (profile_ == Profile::kAgeRamp && span_s > 0) {
        // (t - t_0) / (t_newest - t_0), times relative to t_newest.
        r = 1.0 - 1e-9 * static_cast<double>(t - w.t_newest) / t0_s;
      }
      px = static_cast<float>(255.0 * (floor + (1.0 - floor) * r));
    }
    ++rank;
  }
  return stamp_middle_ ? middle : t_ns;
}

std::vector<float> EventMap::BuildPositive(int64_t t_ns) {
  std::vector<float> out(positive_.size());
  Positive(t_ns, out.data());
  return out;
}

std::shared_ptr<const TrackingImage> EventMap::BuildPositiveImage(int64_t t_ns) {
  std::vector<float> values(positive_.size());
  const int64_t stamp = Positive(t_ns, values.data());
  return std::make_shared<const TrackingImage>(rect_.width(), rect_.height(), std::move(values),
                                               rect_.valid_mask(), stamp, ImageKind::kPositive);
}

double EventMap::ExpectedLagS(double normal_speed_px_s) const {
  const Window& w = last_window_;
  if (w.n == 0) return 0.0;
  const double since_newest_s = 1e-9 * static_cast<double>(last_build_ns_ - w.t_newest);
  const double span_s = 1e-9 * static_cast<double>(w.t_newest - w.t_oldest);
  if (profile_ == Profile::kFlat) return since_newest_s + 0.5 * span_s;
  // The ramp's length: from its zero (one mean event interval before the
  // oldest) to the newest event.
  const double ramp_s = w.n > 1 ? span_s * static_cast<double>(w.n) / static_cast<double>(w.n - 1) : 0.0;
  if (LagCompensationOffsetFree(lag_compensation_))
    return since_newest_s + OffsetFreeLagS(normal_speed_px_s, ramp_s);
  // The ramp on the pixel grid: a column covers [c - 0.5, c + 0.5], so the
  // continuous ramp is a pixel longer and steps down half a pixel ahead of
  // the newest column (LagModel.AgeRampedEventMapHasItsMinimumAtTheNewestEdge).
  const double v = std::abs(normal_speed_px_s);
  if (v == 0) return since_newest_s + EventMapRampLagS(0.0, ramp_s, blur_sigma_px_, options_.ramp_floor);
  return since_newest_s +
         std::max(0.0, EventMapRampLagS(v, ramp_s + 1 / v, blur_sigma_px_, options_.ramp_floor) - 0.5 / v);
}

std::shared_ptr<const TrackingImage> EventMap::Build(int64_t t_ns) {
  const int64_t stamp = Positive(t_ns, positive_.data(), &last_window_);
  last_build_ns_ = t_ns;
  since_build_ = 0;
  std::vector<float> values(positive_.size());
  blur_.BlurNegative(positive_.data(), values.data());
  if (options_.quantize_8bit) RoundNegativeTo8Bit(values.data(), values.size());
  if (LagCompensationOffsetFree(lag_compensation_) && last_window_.n > 0) {
    // A pixel with an event in the window holds >= 255 / n (the ramp's
    // oldest at floor 0); half of that tells it from an empty one.
    OffsetFreeNegative(positive_.data(), values.size(), 0.5f * 255.f / static_cast<float>(last_window_.n),
                       values.data());
  }
  return std::make_shared<const TrackingImage>(rect_.width(), rect_.height(), std::move(values),
                                               rect_.valid_mask(), stamp);
}

}  // namespace evtrack
