#pragma once
// The Sequence interface: what every input (the project's own folder format,
// ROS bags, MVSEC/DSEC HDF5, ECD text, the simulator's built-in names) looks
// like to the rest of the program. Formats register an opener by name
// (see RegisterSequenceFormat); OpenSequence picks the first whose probe
// accepts the path.
//
// Times: int64 ns, on the source's own clock (no rebasing: "t in seconds from
// the start of the sequence" in the CLI means t_begin_ns() + t).
// Events: raw pixels of each camera (rectify with rig().RectifyPixel unless
// rig().events_rectified). Ground truth: T_world_leftcam of the RAW left camera.
// Depth: rectified left camera, metres along the optical axis, 0 = no surface.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/events.h"
#include "core/status.h"
#include "core/trajectory.h"

namespace evtrack {

// One camera's events, delivered in time order chunk by chunk, so memory
// stays bounded for any sequence length.
//
// Ordering and range policy (every reader; docs in each reader's header):
// a timestamp smaller than the previous event's is an error naming the file
// and the line / element / message (a bag's overlapping messages are the one
// documented repair: they are merged in time order); equal timestamps and
// repeated identical events are legal (a sensor emits many events per
// microsecond) and are delivered unchanged; a pixel outside the sensor, a
// non-finite or out-of-range (beyond +-9.2e9 s) stamp is an error.
class EventSource {
 public:
  virtual ~EventSource() = default;
  // Appends to *out every not-yet-delivered event with t_ns < t_end_ns, in
  // time order. Errors name the file and the offset/line.
  virtual Status ReadUntil(int64_t t_end_ns, EventStream* out) = 0;
  // True once every event has been delivered.
  virtual bool Done() const = 0;
  // Stamp of the next event ReadUntil would deliver (*has = false at the end
  // or if the source cannot tell), reading ahead at most one block. Lets
  // callers jump over empty stretches of time.
  virtual Status PeekNextTime(bool* has, int64_t* t_ns) {
    (void)t_ns;
    *has = false;
    return Status::Ok();
  }
};

// Reads *src from t_begin_ns to its end in chunks of at most step_ns of event
// time, calling fn(chunk) for each non-empty chunk. Stretches without events
// are jumped over (PeekNextTime), so the work follows the number of events,
// not the time span (one stray stamp years ahead costs one step). Stops early
// (successfully) at the first chunk starting at or after t_stop_ns.
Status ForEachEventChunk(EventSource* src, int64_t t_begin_ns, int64_t step_ns,
                         const std::function<Status(const EventStream& chunk)>& fn,
                         int64_t t_stop_ns = INT64_MAX);

// Ground-truth depth frames (rectified left camera, row-major H x W).
class DepthSource {
 public:
  virtual ~DepthSource() = default;
  virtual size_t size() const = 0;
  virtual int64_t t_ns(size_t i) const = 0;
  virtual Status Read(size_t i, std::vector<float>* depth_m) = 0;
  // Index of the frame with the stamp nearest to t (size() must be > 0;
  // the first of equally near frames). Inline: the interface needs no
  // reader library.
  size_t Nearest(int64_t t) const {
    size_t best = 0;
    int64_t best_dt = INT64_MAX;
    for (size_t i = 0; i < size(); ++i) {
      const int64_t dt = t_ns(i) > t ? t_ns(i) - t : t - t_ns(i);
      if (dt < best_dt) {
        best_dt = dt;
        best = i;
      }
    }
    return best;
  }
};

struct EventCounts {
  uint64_t total = 0;
  uint64_t positive = 0;
  uint64_t negative = 0;
};

struct TopicInfo {
  std::string name;
  std::string type;
  uint64_t messages = 0;
};

class Sequence {
 public:
  virtual ~Sequence() = default;
  virtual std::string name() const = 0;
  virtual std::string format() const = 0;  // "evtrack", "rosbag", "mvsec", "dsec", "ecd", ...
  virtual std::string path() const = 0;
  virtual const StereoRig& rig() const = 0;
  virtual bool has_right() const { return rig().has_right; }
  virtual int64_t t_begin_ns() const = 0;
  virtual int64_t t_end_ns() const = 0;
  // A fresh cursor at the start of the camera's events.
  virtual Status OpenEvents(CameraSide side, std::unique_ptr<EventSource>* out) const = 0;
  // Ground truth T_world_leftcam, or nullptr.
  virtual const Trajectory* groundtruth() const { return nullptr; }
  virtual bool has_depth() const { return false; }
  virtual Status OpenDepth(std::unique_ptr<DepthSource>* out) const {
    out->reset();
    return Status::Error(path() + ": this sequence has no ground-truth depth");
  }
  // Optional: event counts without decoding everything (formats that know them).
  virtual bool KnownEventCounts(CameraSide, EventCounts*) const { return false; }
  // Topics / datasets with message types and counts, for `info` (formats with topics).
  virtual std::vector<TopicInfo> topics() const { return {}; }
  // Decoder remarks for `info` (skipped words, a truncated tail, ...), each
  // naming the file; empty for a clean input.
  virtual std::vector<std::string> notes() const { return {}; }
  // External-trigger events the input records (kept apart from the change-
  // detection events), or -1 if the format has none.
  virtual int64_t trigger_count() const { return -1; }
};

struct SequenceOpenOptions {
  std::string dataset_config;  // --dataset configs/datasets/X.yaml (may be empty)
  double duration_s = -1;      // built-in sequences: length (<= 0: default)
  int64_t seed = -1;           // built-in sequences: seed (< 0: the catalogue's)
};

using SequenceProbeFn = std::function<bool(const std::string& path)>;
using SequenceOpenFn = std::function<Status(const std::string& path, const SequenceOpenOptions& options,
                                            std::unique_ptr<Sequence>* out)>;

// Registers a format (called from RegisterAllSequenceFormats; order = priority).
void RegisterSequenceFormat(const std::string& name, SequenceProbeFn probe, SequenceOpenFn open);

// Opens a path or a built-in name. Unknown inputs are refused by name.
Status OpenSequence(const std::string& path_or_name, const SequenceOpenOptions& options,
                    std::unique_ptr<Sequence>* out);

// Names of registered formats (for messages).
std::vector<std::string> RegisteredSequenceFormats();

// Defined in core/io/formats.cc: one line per format module.
void RegisterAllSequenceFormats();

}  // namespace evtrack
