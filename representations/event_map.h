#pragma once
// EventMap ("em"): the latest N events with t <= t (rectified, each on its
// nearest pixel) drawn on a zero image I; then the tracking image
// Ibar = 255 - G * I (Gaussian, 5x5 by default), like the TS.
//
// What a pixel holds (option `profile`; intensities 0..255; a pixel takes
// the value of its NEWEST event in the window, 0 where none):
//   flat      (the paper's EM) 255 for every pixel that fired, whatever the
//             event's age. A moving edge leaves a band v W px wide (W = the
//             window's span of event time, v the normal speed) whose inside
//             is flat: the minimum is undetermined over the band.
//   age_ramp  255 (f + (1 - f) r), r = (t_e - t_0) / (t_newest - t_0): a
//             time surface whose decay is linear and whose length is the
//             EM's own window, t_0 = t_oldest - (t_newest - t_oldest) /
//             (n - 1) (one mean event interval before the oldest of the n
//             events used, so r >= 1 / n > 0); the newest event 255, the
//             oldest ~255 f. f = option `ramp_floor` in [0, 1) (0: down to
//             ~0). Along a moving edge the band slopes up to the newest
//             edge, where the negative has its minimum (docs/lag.md "The
//             event map"; lag_model.h EventMapRampLagS).
//   rank_ramp the same with r = (n - k) / n for the k-th newest event
//             (k = 0 .. n - 1): by event index instead of time; equal to
//             age_ramp at a steady event rate, blind to bursts in it.
// ramp_floor must be 0 with flat (it has no ramp).
// The window is the same in all three (the latest N events: it does not
// fade when the camera slows, which a time surface does). With a ramp the
// band has a trail to keep unblurred: lag_compensation offset_free (and
// offset_free_predict, offset_free_predict_age) keep 255 - I at every pixel
// with an event in the window (I > 0) and the blurred negative elsewhere
// (OffsetFreeNegative, as the time surface's ESVO2 image); with flat they
// are refused (every pixel with an event would be 0: no minimum at all).
//
// Memory: a ring of the latest N USED events (those inside the rectified
// image and accepted by polarity), 12 bytes each; it never grows with the
// stream. Build is O(N + W*H).
//
// When to build (option `trigger`, trigger_every_n_events()):
//   rate     (default) at the same fixed rate as the TS (100 Hz);
//   every_n  whenever N new left events arrived, as the reference's EM-only
//            tracker. Option `every_n_check` says when that is checked:
//            event (default): the odometry (solvers/vo/odometry.h) ticks at
//              the N-th new raw left event, however often that is;
//            tracking_rate: on the pipeline.tracking_rate_hz grid, at the
//              first grid time with >= N new raw left events since the last
//              tick, as the original (its check sits in a 100 Hz loop), so at
//              most tracking_rate_hz solves per second.
// quantize_8bit: the blurred image is rounded to an integer 0..255 before
// the negative, as the original's GaussianBlur on its 8-bit event map.
// Stamp of the pose it gives (option `stamp`): the frame time t (default),
// or window_middle = (t of the oldest + t of the newest event used) / 2, as
// the reference. TrackingImage::t_ns() carries that stamp.
// If fewer than N events exist, all of them are used.
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "representations/event_rectifier.h"
#include "representations/image_ops.h"
#include "representations/polarity_filter.h"
#include "representations/representation.h"

namespace evtrack {

struct EventMapOptions {
  int num_events = 4000;          // N (paper: 2000, 3000, 4000, 5000; TSEM: 4000)
  int blur_kernel = 5;            // odd; 1 = no blur
  double blur_sigma = 0.0;        // <= 0: from the size (OpenCV rule)
  std::string polarity = "both";  // both | on | off
  std::string stamp = "frame";    // frame | window_middle
  std::string profile = "flat";   // flat | age_ramp | rank_ramp (see above)
  double ramp_floor = 0.0;        // f in [0, 1): the ramp's oldest value / 255 (see above)
  std::string trigger = "rate";   // rate | every_n (see above)
  // none | predict | warp | warp_point | predict_age (representations/
  // lag_model.h), the modelled lag being t - the window's middle (with a
  // ramp profile: the blurred ramp's, EventMapRampLagS); with a ramp profile
  // also offset_free, offset_free_predict (lag: half a pixel of motion) and
  // offset_free_predict_age (see above); the tracker's modes need
  // stamp: frame.
  std::string lag_compensation = "none";
  // With trigger every_n: event | tracking_rate (see above).
  std::string every_n_check = "event";
  // The original's 8-bit blurred image (see above).
  bool quantize_8bit = false;

  template <class Self, class V>
  static void Fields(Self& s, V&& v) {
    v("num_events", s.num_events);
    v("blur_kernel", s.blur_kernel);
    v("blur_sigma", s.blur_sigma);
    v("polarity", s.polarity);
    v("stamp", s.stamp);
    v("profile", s.profile);
    v("ramp_floor", s.ramp_floor);
    v("trigger", s.trigger);
    v("lag_compensation", s.lag_compensation);
    v("every_n_check", s.every_n_check);
    v("quantize_8bit", s.quantize_8bit);
  }

  void Read(YamlReader& r);  // throws Error naming file and key; calls r.Finish()
  bool Check(std::string* why) const;
  YAML::Node ToYaml() const { return FieldsToYaml(*this); }
};

class EventMap : public Representation {
 public:
  EventMap(const StereoRig& rig, CameraSide side, const EventMapOptions& options = {});
  static std::unique_ptr<Representation> Create(YamlReader* options, const StereoRig& rig, CameraSide side);

  std::string name() const override { return "em"; }
  YAML::Node OptionsYaml() const override { return options_.ToYaml(); }
  void AddEvents(const EventView& events) override;
  std::shared_ptr<const TrackingImage> Build(int64_t t_ns) override;
  std::vector<float> BuildPositive(int64_t t_ns) override;
  std::shared_ptr<const TrackingImage> BuildPositiveImage(int64_t t_ns) override;
  uint64_t trigger_every_n_events() const override {
    return options_.trigger == "every_n" ? static_cast<uint64_t>(options_.num_events) : 0;
  }
  // The lag of the last Build's minimum behind an edge of normal speed v:
  // flat: build time - window middle (the same for any speed); age_ramp /
  // rank_ramp: build time - newest event + EventMapRampLagS(v, window,
  // blur); offset-free: build time - newest event + OffsetFreeLagS(v,
  // window).
  double ExpectedLagS(double normal_speed_px_s) const override;
  LagCompensation lag_compensation() const override { return lag_compensation_; }
  bool every_n_on_rate_grid() const override { return options_.every_n_check == "tracking_rate"; }
  uint64_t events_added() const override { return events_added_; }
  int width() const override { return rect_.width(); }
  int height() const override { return rect_.height(); }

  const EventMapOptions& options() const { return options_; }
  // Events currently buffered (<= N).
  size_t buffered() const { return count_; }
  // Used events that arrived since the last Build (for trigger: every_n).
  uint64_t events_since_build() const { return since_build_; }
  bool NewWindowReady() const { return since_build_ >= static_cast<uint64_t>(options_.num_events); }
  void Reset();

 private:
  // The window of the latest used events with t <= t_ns.
  struct Window {
    size_t n = 0;                        // events in it
    int64_t t_newest = 0, t_oldest = 0;  // their stamps (n > 0)
  };
  // Fills out (zeroed first) with the window at t_ns (values per profile);
  // returns the stamp; *window (may be null): the window used.
  int64_t Positive(int64_t t_ns, float* out, Window* window = nullptr) const;

  EventMapOptions options_;
  PolarityMode polarity_ = PolarityMode::kBoth;
  bool stamp_middle_ = false;
  enum class Profile { kFlat, kAgeRamp, kRankRamp } profile_ = Profile::kFlat;
  double blur_sigma_px_ = 1.0;
  LagCompensation lag_compensation_ = LagCompensation::kNone;
  Window last_window_;         // of the last Build
  int64_t last_build_ns_ = 0;  // its time
  EventRectifier rect_;
  GaussianBlurNegative blur_;
  std::vector<int32_t> ring_idx_;
  std::vector<int64_t> ring_t_;
  size_t head_ = 0;   // next write position
  size_t count_ = 0;  // valid entries (<= N)
  std::vector<float> positive_;
  uint64_t events_added_ = 0, since_build_ = 0;
};

}  // namespace evtrack
