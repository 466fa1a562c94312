#pragma once
// EventMap ("em"): the latest N events with t <= t (rectified, each on its
// nearest pixel) set to 255 on a zero image; then the tracking image
// Ibar = 255 - G * I (Gaussian, 5x5 by default), like the TS.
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
  std::string trigger = "rate";   // rate | every_n (see above)
  // none | predict | warp | warp_point (representations/lag_model.h), the
  // lag being t - the window's middle; needs stamp: frame.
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
  // Build time - window middle of the last Build (the same for any speed).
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
  // Fills out (zeroed first) with the window at t_ns; returns the stamp;
  // *t_middle_ns (may be null): the window's middle (t_ns if empty).
  int64_t Positive(int64_t t_ns, float* out, int64_t* t_middle_ns = nullptr) const;

  EventMapOptions options_;
  PolarityMode polarity_ = PolarityMode::kBoth;
  bool stamp_middle_ = false;
  LagCompensation lag_compensation_ = LagCompensation::kNone;
  double last_lag_s_ = 0;  // of the last Build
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
