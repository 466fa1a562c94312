#pragma once
// The offline pipeline: a short loop over the ticks of an Odometry
// (solvers/vo/odometry.h) with progress, snapshots and wall-clock timing.
// Same sequence + config + seed => identical trajectory and frame records
// (timings aside).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/io/sequence.h"
#include "core/map.h"
#include "representations/tracking_image.h"
#include "solvers/tracker_config.h"
#include "solvers/vo/odometry.h"

namespace evtrack {

struct SnapshotData {
  double at_s = 0.0;                  // requested time (s from the sequence begin)
  int64_t t_ns = 0;                   // frame time
  SE3 T_world_cam;                    // rectified left camera (tracked pose, or the held pose if lost)
  const SemiDenseMap* map = nullptr;  // world frame
  std::shared_ptr<const TrackingImage> ts, em;
  const PinholeCamera* cam = nullptr;  // rectified
};
using SnapshotFn = std::function<Status(const SnapshotData&)>;

struct RunOptions {
  uint64_t seed = 1;       // tracker's random choices (point sampling)
  double start_s = -1.0;   // from the sequence begin; < 0: begin
  double end_s = -1.0;     // from the sequence begin; < 0: end
  std::string map_source;  // empty: the config's pipeline.map
  std::string reinit;      // empty: the config's pipeline.reinit
  std::vector<double> snapshot_at_s;
  SnapshotFn on_snapshot;       // called once per snapshot time (required if any)
  bool progress = true;         // progress bar on a terminal
  double event_chunk_s = 0.01;  // only affects I/O granularity, never results
};

struct PipelineResult {
  OdometryResult odometry;
  std::string map_source;  // resolved
  std::string reinit;      // resolved: gt | map
  YAML::Node effective_config;
  double processed_s = 0.0;      // sequence time covered
  double wall_s = 0.0;           // wall-clock time of the loop
  double realtime_factor = 0.0;  // processed_s / wall_s (> 1: faster than real time)
};

// Runs `config` on `seq`. Errors: a map source the sequence cannot serve
// (e.g. --map gt without ground-truth depth), bad configuration blocks, I/O
// failures (named file and offset).
Status RunOfflinePipeline(const Sequence& seq, const TrackerConfig& config, const RunOptions& options,
                          PipelineResult* result);

}  // namespace evtrack
