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
  } else if (LagCompensation l; !ParseLagCompensation(o.lag_compensation, &l)) {
    *key = "lag_compensation";
    *why = "must be none, predict, warp, warp_point or predict_age; got '" + o.lag_compensation + "'";
  } else if (LagCompensationOffsetFree(l)) {
    *key = "lag_compensation";
    *why = "'" + o.lag_compensation +
           "' is a time surface (ts) option; the event map's pixels are all 255, so it has no trail to "
           "keep unblurred";
  } else if (l != LagCompensation::kNone && o.stamp != "frame") {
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

int64_t EventMap::Positive(int64_t t_ns, float* out, int64_t* t_middle_ns) const {
  std::fill(out, out + positive_.size(), 0.f);
  const size_t cap = ring_idx_.size();
  // Walk from the newest entry back; skip entries after t_ns (fed early).
  int64_t t_newest = 0, t_oldest = 0;
  bool any = false;
  for (size_t k = 0; k < count_; ++k) {
    const size_t j = (head_ + cap - 1 - k) % cap;
    const int64_t t = ring_t_[j];
    if (t > t_ns) continue;
    if (!any) t_newest = t;
    t_oldest = t;
    any = true;
    out[ring_idx_[j]] = 255.f;
  }
  const int64_t middle = any ? t_oldest + (t_newest - t_oldest) / 2 : t_ns;
  if (t_middle_ns != nullptr) *t_middle_ns = middle;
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

double EventMap::ExpectedLagS(double) const { return last_lag_s_; }

std::shared_ptr<const TrackingImage> EventMap::Build(int64_t t_ns) {
  int64_t middle = t_ns;
  const int64_t stamp = Positive(t_ns, positive_.data(), &middle);
  last_lag_s_ = 1e-9 * static_cast<double>(t_ns - middle);
  since_build_ = 0;
  std::vector<float> values(positive_.size());
  blur_.BlurNegative(positive_.data(), values.data());
  if (options_.quantize_8bit) RoundNegativeTo8Bit(values.data(), values.size());
  return std::make_shared<const TrackingImage>(rect_.width(), rect_.height(), std::move(values),
                                               rect_.valid_mask(), stamp);
}

}  // namespace evtrack
