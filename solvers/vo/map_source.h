#pragma once
// MapSource: where the odometry's semi-dense map comes from (a seam of
// solvers/vo/odometry.h). Built-ins: "gt" (from ground-truth depth at
// ground-truth poses, solvers/gt_map.h: tracking-only studies) and, with the
// stereo mapper, "stereo" (ESVO's mapper: full visual odometry).
//
// Each tick, after the new events are fed and before the pose is predicted,
// the odometry calls Update(); the source decides whether a map is due (its
// own rate) and, if it builds one, replaces *map (points in the WORLD frame,
// T_world_ref and t_ns of the frame it was built in). It may keep the
// previous map (too few points), saying why. A source must be deterministic:
// the same inputs give the same map.
//
// Adding a source: one class deriving from MapSource and one
// RegisterMapSource() line (built-ins: RegisterBuiltinMapSources in
// map_source.cc). Its options are the tracker config's top-level block named
// by `config_block` (e.g. `gt_map:`, `mapper:`).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/config.h"
#include "core/events.h"
#include "core/io/sequence.h"
#include "core/map.h"
#include "core/status.h"
#include "core/trajectory.h"
#include "representations/representation.h"

namespace evtrack {

struct MapInputs {
  int64_t t_ns = 0;        // the tick
  int64_t t_start_ns = 0;  // first tick time minus one tick (the odometry's start)
  const Sequence* seq = nullptr;
  const StereoRig* rig = nullptr;
  // Fed with every left (right) event with t <= t_ns. ts_right is null unless
  // needs_right_events(). Build()/BuildPositiveImage() may be called.
  Representation* ts_left = nullptr;
  Representation* ts_right = nullptr;
  // Raw events with t in [t_ns - recent_window_s(), t_ns] (time-sorted).
  const EventStream* recent_left = nullptr;
  const EventStream* recent_right = nullptr;  // null unless needs_right_events()
  // Poses of the rectified left camera (T_world_cam) of every tracked frame
  // so far, time-sorted, and the current pose (last estimate, the held pose
  // after a loss, or the initial pose before the first frame).
  const Trajectory* tracked = nullptr;
  bool have_pose = false;
  SE3 T_world_cam;
  // The track was lost and the odometry waits for a new map (reinit `map`):
  // a source that can re-initialise should do so now.
  bool tracking_lost = false;
};

struct MapUpdate {
  bool attempted = false;  // a map was due and the source tried
  bool replaced = false;   // *map was replaced
  std::string why_kept;    // attempted && !replaced: why the previous map stays
  int points = 0;          // points the attempt produced
  double map_ms = 0.0;     // CPU time of the source this tick
};

class MapSource {
 public:
  virtual ~MapSource() = default;
  virtual std::string name() const = 0;
  // Whether the odometry must read right-camera events and feed a right TS.
  virtual bool needs_right_events() const { return false; }
  // True for sources built from ground truth (gt): only they allow
  // `reinit gt`, a restart from the ground-truth pose (tracking-only studies).
  virtual bool uses_ground_truth() const { return false; }
  // History of raw events the source needs in MapInputs::recent_*.
  virtual double recent_window_s() const = 0;
  virtual Status Update(const MapInputs& in, SemiDenseMap* map, MapUpdate* update) = 0;
  // The source's effective options (written into the run's config.yaml).
  virtual YAML::Node ToYaml() const { return YAML::Node(); }
};

// options: the source's YAML block (may be empty). Throws Error naming the
// file and key for bad options, or when the sequence lacks what the source
// needs (e.g. "gt" without ground-truth depth).
using MapSourceFactory = std::function<std::unique_ptr<MapSource>(YamlReader* options, const Sequence& seq)>;

struct MapSourceRegistration {
  std::string config_block;  // top-level key of the tracker config holding the options
  // Reads every key of the block, calls Finish() and returns the effective
  // options (defaults filled); throws Error naming the file and key. Used to
  // validate a config before any run and to write the effective config.
  std::function<YAML::Node(YamlReader* options)> effective_options;
  MapSourceFactory create;
};

// Registers `name` (CHECK-fails on a duplicate).
void RegisterMapSource(const std::string& name, MapSourceRegistration registration);
// nullptr for an unknown name.
const MapSourceRegistration* FindMapSource(const std::string& name);
// Throws Error for an unknown name (listing the known ones).
std::unique_ptr<MapSource> CreateMapSource(const std::string& name, YamlReader* options, const Sequence& seq);
std::vector<std::string> MapSourceNames();

}  // namespace evtrack
