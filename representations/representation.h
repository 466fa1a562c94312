#pragma once
// Representation: an event representation that the tracker aligns a map onto
// (time surface "ts", event map "em", or any class registered by name).
//
// Contract
// - Built for ONE camera of a StereoRig (`side`, usually the left). Events are
//   fed in RAW pixels of that camera, exactly as an EventSource delivers them
//   (time-sorted, each event once, in order across calls). They are rectified
//   internally through a per-raw-pixel lookup table (EventRectifier, see
//   representations/event_rectifier.h): O(1) per event, each event lands on
//   the nearest rectified pixel; no per-frame image remap.
// - Build(t_ns) returns the NEGATIVE tracking image Ibar = 255 - G * I at t_ns
//   in rectified pixels (0 = strong/recent events, 255 = blank), with the
//   rectification validity mask. Only events with t <= t_ns are meant to be in
//   it: feed events up to t_ns, then build (a TS cannot roll back a pixel that
//   an event after t_ns has overwritten; it shows such a pixel as 255, i.e.
//   "now").
// - Memory is bounded: per-pixel state (TS) or the latest N events (EM).
// - Not thread-safe; one instance per stream. The returned image is
//   immutable and independent of later calls (safe to keep or share).
//
// Adding a representation: one class deriving from Representation, with a
// static factory matching RepresentationFactory, plus one line in
// representations/builtin_representations.cc (or a RegisterRepresentation
// call from user code before the first CreateRepresentation).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/config.h"
#include "core/events.h"
#include "representations/lag_model.h"
#include "representations/tracking_image.h"

namespace evtrack {

class Representation {
 public:
  virtual ~Representation() = default;
  virtual std::string name() const = 0;  // "ts", "em", ...
  // The effective options (defaults filled), for the run's config.yaml.
  virtual YAML::Node OptionsYaml() const { return YAML::Node(YAML::NodeType::Map); }
  // Feeds events of the rig's camera `side`, RAW pixels, time-sorted, each
  // event exactly once, in order across calls. Events outside the raw sensor
  // or rectifying outside the rectified image are counted but not used.
  virtual void AddEvents(const EventView& events) = 0;
  // The negative tracking image Ibar = 255 - G * I at time t_ns (events with
  // t <= t_ns), rectified pixels, with validity mask. The image's t_ns() is
  // the time the pose it yields should be stamped with: t_ns itself, except
  // for an EM configured with `stamp: window_middle`.
  virtual std::shared_ptr<const TrackingImage> Build(int64_t t_ns) = 0;
  // The positive image I (0..255, row-major, rectified size; before any
  // median/blur/negative) at t_ns, for export and tests.
  virtual std::vector<float> BuildPositive(int64_t t_ns) = 0;
  // The positive image I at t_ns as a sampled image (kind kPositive, the
  // rectification mask, the one bicubic sampler): what the stereo mapper
  // matches. Default: BuildPositive with every pixel valid.
  virtual std::shared_ptr<const TrackingImage> BuildPositiveImage(int64_t t_ns) {
    return std::make_shared<const TrackingImage>(width(), height(), BuildPositive(t_ns),
                                                 std::vector<uint8_t>(), t_ns, ImageKind::kPositive);
  }
  // When to build: > 0 = each time this many new events arrived (the EM's
  // `trigger: every_n`; the odometry then ticks on events, not on the rate
  // grid); 0 = at the fixed tracking rate.
  virtual uint64_t trigger_every_n_events() const { return 0; }
  // With trigger_every_n_events() > 0: true = the N new events are checked
  // only on the tracking-rate grid (at most tracking_rate_hz ticks per s),
  // false = a tick at the N-th new event.
  virtual bool every_n_on_rate_grid() const { return false; }
  // The lag [s] of the last image Build returned behind the camera at its
  // build time, for an edge moving at normal speed normal_speed_px_s
  // (representations/lag_model.h); 0 by default (no lag known).
  virtual double ExpectedLagS(double normal_speed_px_s) const {
    (void)normal_speed_px_s;
    return 0.0;
  }
  // The newest event near rectified position (u, v) at time t_ns: its pixel
  // and its age [s] (the image's own clock, lag_compensation *_age). False
  // where it keeps none (default: no clock; the time surface has one).
  virtual bool NewestEventNear(double u, double v, int64_t t_ns, double* x_px, double* y_px,
                               double* age_s) const {
    (void)u, (void)v, (void)t_ns, (void)x_px, (void)y_px, (void)age_s;
    return false;
  }
  // How the tracker compensates that lag (option lag_compensation).
  virtual LagCompensation lag_compensation() const { return LagCompensation::kNone; }
  // Events passed to AddEvents so far (all of them, used or not).
  virtual uint64_t events_added() const = 0;
  // Rectified image size (the size of every image Build returns).
  virtual int width() const = 0;
  virtual int height() const = 0;
};

// Factory: `options` may be null (defaults), else a YAML map holding this
// representation's keys; the factory reads every key and calls Finish(), so
// an unknown key, a wrong type or an out-of-range value throws evtrack::Error
// naming the file and the key.
using RepresentationFactory = std::function<std::unique_ptr<Representation>(
    YamlReader* options, const StereoRig& rig, CameraSide side)>;

// Registers `name` (CHECK-fails on a duplicate name).
void RegisterRepresentation(const std::string& name, RepresentationFactory factory);

// name: "ts" or "em" (or any registered name). Throws evtrack::Error for an
// unknown name (listing the known ones), bad options, or a rig without a
// valid rectified camera.
std::unique_ptr<Representation> CreateRepresentation(const std::string& name, YamlReader* options,
                                                     const StereoRig& rig,
                                                     CameraSide side = CameraSide::kLeft);

// Registered names, sorted.
std::vector<std::string> RepresentationNames();

// Defined in builtin_representations.cc: the one list of built-in
// registrations (called once, lazily, by the functions above).
void RegisterBuiltinRepresentations();

}  // namespace evtrack
