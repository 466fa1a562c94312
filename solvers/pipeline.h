#pragma once
// The deterministic offline tracking pipeline: ONE loop in time order over a
// Sequence's left events, read in chunks (memory bounded: the TS is per-pixel
// state, the EM keeps its latest N events, the map builder keeps the last
// event window).
//
// Tracking ticks t_k = t0 + k / tracking_rate_hz (k >= 1, integer ns),
// t0 = sequence begin + start. At each tick, in this order:
//  1. feed the left events with t <= t_k to the TS (and to the EM when the
//     policy may use it or snapshots are asked for);
//  2. refresh the ground-truth map when due (gt_map.rate_hz; the first as
//     soon as one event window has elapsed); while no map exists, ticks are
//     skipped (not recorded);
//  3. initial guess: the ground-truth pose for the first frame (and after a
//     loss, at the next map refresh), else the last pose (or a
//     constant-velocity prediction, tracker.motion_model);
//  4. build the TS, sample the points (seed mixed with the frame index),
//     degeneracy check on the TS problem, policy decision, build the EM if
//     chosen, solve;
//  5. record the FrameRecord; a tracked pose goes to the trajectory, a lost
//     frame does not; after a loss, frames are recorded lost ("waiting for a
//     map refresh") until the next refresh restarts from ground truth.
// The trajectory holds T_world_leftcam of the RAW left camera
// (T_world_rect * T_rect_raw), stamped with the tracking image's t_ns().
// Same sequence + config + seed => identical trajectory and frame records
// (timings aside).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/io/sequence.h"
#include "core/map.h"
#include "core/trajectory.h"
#include "representations/tracking_image.h"
#include "solvers/frame_record.h"
#include "solvers/tracker_config.h"

namespace evtrack {

struct SnapshotData {
  double at_s = 0.0;                  // requested time (s from the sequence begin)
  int64_t t_ns = 0;                   // frame time
  SE3 T_world_cam;                    // rectified left camera (tracked pose, or guess if lost)
  const SemiDenseMap* map = nullptr;  // world frame
  std::shared_ptr<const TrackingImage> ts, em;
  const PinholeCamera* cam = nullptr;  // rectified
};
using SnapshotFn = std::function<Status(const SnapshotData&)>;

struct RunOptions {
  uint64_t seed = 1;      // tracker's random choices (point sampling)
  double start_s = -1.0;  // from the sequence begin; < 0: begin
  double end_s = -1.0;    // from the sequence begin; < 0: end
  std::string map_source = "gt";
  std::vector<double> snapshot_at_s;
  SnapshotFn on_snapshot;       // called once per snapshot time (required if any)
  bool progress = true;         // progress bar on a terminal
  double event_chunk_s = 0.01;  // only affects I/O granularity, never results
};

struct RunResult {
  Trajectory trajectory;  // T_world_rawleft per tracked frame
  std::vector<FrameRecord> frames;
  int lost_frames = 0;
  int map_refreshes = 0;       // replaced maps
  int map_refreshes_kept = 0;  // refreshes that kept the previous map
  uint64_t events_left = 0;
  double processed_s = 0.0;      // sequence time covered
  double wall_s = 0.0;           // wall-clock time of the loop
  double realtime_factor = 0.0;  // processed_s / wall_s (> 1: faster than real time)
  // Means over recorded frames (build/degeneracy means over frames where built).
  double tracker_ms_mean = 0.0, iterations_mean = 0.0;
  double ts_build_ms_mean = 0.0, em_build_ms_mean = 0.0, degeneracy_ms_mean = 0.0;
  double frame_ms_mean = 0.0;  // ts + em + degeneracy + solve
  int em_frames = 0;
};

// Runs `config` on `seq`. Errors: no ground truth / depth for --map gt, bad
// representation blocks, I/O failures (named file and offset).
Status RunOfflinePipeline(const Sequence& seq, const TrackerConfig& config, const RunOptions& options,
                          RunResult* result);

}  // namespace evtrack
