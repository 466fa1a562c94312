#pragma once
// TimeSurface ("ts"): per rectified pixel the timestamp of its latest event;
// at a query time t
//   I(x) = 255 * exp(-(t - t_last(x)) / decay)   (0 where no event yet),
// then optionally a median filter (the reference uses 3x3), then the
// tracking image Ibar = 255 - G * I (Gaussian, 5x5 by default); with
// quantize_8bit, I and G * I are rounded to integers (round half to even) as
// the original's 8-bit images are.
//
// Cost: AddEvents is O(1) per event (one LUT read, one store). Build is
// O(W*H) per frame in ONE pass over the rows (decay with a polynomial exp,
// relative error < 3e-7, no libm call; separable blur through a ring of
// rows; negative), vectorised, AVX2 / AVX-512 picked at run time, into the
// buffer of an earlier image when nobody holds that one any more (no
// allocation, no page faults). Memory: one int32 per rectified pixel
// (~360 KB at 346x260) plus scratch, independent of the stream length.
// Pixels whose latest event is older than 24 decays (255 * exp(-24) ~ 1e-8)
// are exactly 0. The caller builds at a fixed rate (100 Hz in the paper and
// ESVO).
//
// Timestamps are kept as int32 ticks after a moving origin: 1 tick = 1 ns
// (exact) for decays up to 44 ms, else ceil(24 decay / (2^30 - 2)) ns (times
// floored to a tick, < 3e-8 decay). When an event lies 2^30 ticks (~1.07 s
// at 1 ns) after the origin, the origin moves to it and every pixel is
// shifted (one pass over the pixels, about once a second); pixels then more
// than 2^30 ticks older than that event are forgotten, which only a Build
// at a time before that event could have seen.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "representations/event_rectifier.h"
#include "representations/image_ops.h"
#include "representations/polarity_filter.h"
#include "representations/representation.h"

namespace evtrack {

// The exp of the time surface: exp(-a) for a in [0, 24] with relative error
// < 3e-7 (degree-6 polynomial of 2^f and exponent bits; no libm call, so it
// vectorises). Exposed for its error test.
float TimeSurfaceExpNeg(double a);

struct TimeSurfaceOptions {
  double decay_s = 0.03;          // paper / ESVO: 30 ms
  int blur_kernel = 5;            // odd; 1 = no blur (paper: 5x5)
  double blur_sigma = 0.0;        // <= 0: from the size (OpenCV rule; 5 -> binomial 1 4 6 4 1)
  std::string polarity = "both";  // both | on | off
  int median_filter = 0;          // 0 = off, 3 or 5 (reference: 3)
  // The original's 8-bit images: the positive TS rounded to an integer in
  // 0..255 before the median filter (cv::Mat::convertTo CV_8U), and the
  // blurred image rounded again before the negative (GaussianBlur on mono8).
  bool quantize_8bit = false;
  // none | predict | warp | warp_point | offset_free: how the tracker
  // removes the ridge's lag behind the edges (representations/lag_model.h,
  // solvers/vo/lag_compensation.h). offset_free changes Build: the tracking
  // image is 255 - I where I >= kOffsetFreeMinValue (a pixel with an event),
  // 255 - G * I elsewhere (ESVO2's OS-TS); BuildPositive is unchanged.
  std::string lag_compensation = "none";

  template <class Self, class V>
  static void Fields(Self& s, V&& v) {
    v("decay_s", s.decay_s);
    v("blur_kernel", s.blur_kernel);
    v("blur_sigma", s.blur_sigma);
    v("polarity", s.polarity);
    v("median_filter", s.median_filter);
    v("quantize_8bit", s.quantize_8bit);
    v("lag_compensation", s.lag_compensation);
  }

  // Reads the keys above from `r` and calls r.Finish(); throws Error naming
  // file and key on a wrong type or value.
  void Read(YamlReader& r);
  bool Check(std::string* why) const;
  YAML::Node ToYaml() const { return FieldsToYaml(*this); }
};

class TimeSurface : public Representation {
 public:
  // CHECK-fails on invalid options (validate with Check() first, or use
  // Create / CreateRepresentation, which throw).
  TimeSurface(const StereoRig& rig, CameraSide side, const TimeSurfaceOptions& options = {});
  // Factory for the registry ("ts").
  static std::unique_ptr<Representation> Create(YamlReader* options, const StereoRig& rig, CameraSide side);

  std::string name() const override { return "ts"; }
  YAML::Node OptionsYaml() const override { return options_.ToYaml(); }
  void AddEvents(const EventView& events) override;
  std::shared_ptr<const TrackingImage> Build(int64_t t_ns) override;
  std::vector<float> BuildPositive(int64_t t_ns) override;
  std::shared_ptr<const TrackingImage> BuildPositiveImage(int64_t t_ns) override;
  // TimeSurfaceLagS at the options' decay and blur (tabulated).
  double ExpectedLagS(double normal_speed_px_s) const override;
  // The newest event among the pixels of the 4x4 the bicubic sampler reads
  // at (u, v) that hold one (positive value >= kOffsetFreeMinValue: age <=
  // decay ln(255 / kOffsetFreeMinValue)): its pixel and its age t_ns -
  // t_last; false if none holds one.
  bool NewestEventNear(double u, double v, int64_t t_ns, double* x_px, double* y_px,
                       double* age_s) const override;
  LagCompensation lag_compensation() const override { return lag_compensation_; }
  uint64_t events_added() const override { return events_added_; }
  int width() const override { return rect_.width(); }
  int height() const override { return rect_.height(); }

  const TimeSurfaceOptions& options() const { return options_; }
  // Events used (inside the rectified image and accepted by polarity).
  uint64_t events_used() const { return events_used_; }
  // Latest event time at rectified pixel (x, y), or kNever.
  int64_t last_t_ns(int x, int y) const;
  static constexpr int64_t kNever = INT64_MIN;
  // Forgets every event (pixel state back to kNever, counters to 0).
  void Reset();

 private:
  void Positive(int64_t t_ns, float* out) const;
  void PositiveRows(int64_t t_ns, int y0, int rows, float* out) const;

  // Moves the origin to the tick `rel` (relative to the current one).
  void Rebase(int64_t rel);
  // A TrackingImage with this image's size and mask whose buffer may be
  // overwritten: a pooled one nobody else holds, else a new one.
  std::shared_ptr<TrackingImage> OutputImage(int64_t t_ns, float** values);

  TimeSurfaceOptions options_;
  PolarityMode polarity_ = PolarityMode::kBoth;
  LagCompensation lag_compensation_ = LagCompensation::kNone;
  std::unique_ptr<TimeSurfaceLagTable> lag_table_;  // at the options' decay and blur
  EventRectifier rect_;
  // Per-pixel latest event time in ticks after t_origin_ns_ (see above);
  // kNeverTick = no event yet (or forgotten). Every other value lies in
  // [-(2^30 - 1), 2^30].
  static constexpr int32_t kNeverTick = INT32_MIN;
  std::vector<int32_t> t_last_ticks_;
  int64_t t_origin_ns_ = 0;
  int64_t tick_ns_ = 1;
  bool has_origin_ = false;
  GaussianBlurNegative blur_;
  std::vector<float> positive_;  // scratch
  // Images handed out by Build, reused once only this pool holds them.
  std::vector<std::shared_ptr<TrackingImage>> pool_;
  uint64_t events_added_ = 0, events_used_ = 0;
};

}  // namespace evtrack
