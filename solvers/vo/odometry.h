#pragma once
// Odometry: the one loop that map sources, motion models and estimators plug
// into (ARCHITECTURE.md, data flow). Deterministic and offline: events are
// read in time order in chunks (memory bounded), and Tick(t) runs, in order,
//   1. feed      left events with t' <= t to the TS (and the EM when the
//                policy may use it); right events to a right TS when the map
//                source needs them; the map source's window of recent events;
//   2. map       MapSource::Update (the source decides whether a map is due);
//                while no map exists, ticks record nothing;
//   3. predict   MotionModel::Predict from the poses tracked since the last
//                restart (the first pose: ground truth at the tick if the
//                input has any, to fix the gauge, else the identity);
//   4. decide    build the TS, sample the points (seed mixed with the tick
//                index), degeneracy check on the TS problem, policy decision,
//                build the EM if chosen;
//   5. estimate  Estimator::Estimate;
//   6. record    the FrameRecord (every recorded frame, with its reported
//                pose) and, if tracked, the trajectory.
// After a lost frame, frames are recorded lost ("waiting for a map refresh")
// until the map source next replaces the map; then tracking restarts from
// the ground-truth pose (reinit gt) or from the held last pose (reinit map:
// ground truth is never read after the first pose).
//
// Ticks: every 1 / pipeline.tracking_rate_hz from t_start (k >= 1, integer
// ns), or, when the EM's trigger is every_n, at the stamp of every N-th new
// raw left event, or (em.every_n_check: tracking_rate) at the grid times
// above that follow >= N new raw left events since the last tick (NextTick
// tells the next one).
//
// Poses: T_world_cam of the RECTIFIED left camera inside; the trajectory and
// FrameRecord::T_world_cam are of the RAW left camera (T_world_rect *
// T_rect_raw), stamped with the tracking image's t_ns().
// Same sequence + config + seed => identical trajectory and frame records
// (timings aside).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/io/sequence.h"
#include "core/map.h"
#include "core/trajectory.h"
#include "representations/representation.h"
#include "solvers/degeneracy.h"
#include "solvers/frame_record.h"
#include "solvers/representation_policy.h"
#include "solvers/tracker_config.h"
#include "solvers/vo/estimator.h"
#include "solvers/vo/frame.h"
#include "solvers/vo/map_source.h"
#include "solvers/vo/motion_model.h"

namespace evtrack {

struct OdometryOptions {
  uint64_t seed = 1;             // the estimator's random choices (point sampling)
  std::string map_source;        // empty: the config's pipeline.map (auto resolved)
  std::string reinit;            // empty: the config's pipeline.reinit ("gt" | "map" | "auto")
  int64_t t_start_ns = -1;       // first tick after it; < 0: the sequence begin
  int64_t t_stop_ns = -1;        // no tick after it; < 0: the sequence end
  bool always_build_em = false;  // also feed an EM the policy never asks for (snapshots)
  double event_chunk_s = 0.01;   // I/O granularity only, never results
};

// What a run produced. Means are over solved frames (build / degeneracy
// means over the frames where they ran).
struct OdometryResult {
  Trajectory trajectory;  // T_world_rawleft of each tracked frame
  std::vector<FrameRecord> frames;
  int lost_frames = 0;
  int em_frames = 0;
  int map_updates = 0;       // maps the source delivered
  int map_updates_kept = 0;  // attempts that kept the previous map
  uint64_t events_left = 0, events_right = 0;
  double tracker_ms_mean = 0.0, iterations_mean = 0.0;
  double ts_build_ms_mean = 0.0, em_build_ms_mean = 0.0, degeneracy_ms_mean = 0.0;
  double map_ms_mean = 0.0;    // over ticks where the source worked
  double frame_ms_mean = 0.0;  // ts + em + degeneracy + solve
};

class Odometry {
 public:
  // Creates the representations, policy, map source, motion model and
  // estimator. Throws Error (naming file and key) for a bad config or a
  // map source the sequence cannot serve.
  Odometry(const Sequence& seq, const TrackerConfig& config, const OdometryOptions& options);
  ~Odometry();
  Odometry(const Odometry&) = delete;
  Odometry& operator=(const Odometry&) = delete;

  // Opens the event sources and feeds the events before t_start (warm-up).
  Status Open();
  // Time of the next tick (after the last one, <= t_stop); *have = false
  // when none is left.
  Status NextTick(int64_t* t_ns, bool* have);
  // Runs one tick at t_ns (> the previous tick). *frame (may be null) points
  // at the tick's frame, or is null if the tick recorded nothing.
  Status Tick(int64_t t_ns, const Frame** frame = nullptr);
  // Computes the means; call once after the last tick.
  void Finish();

  const OdometryResult& result() const { return result_; }
  const std::string& map_source_name() const { return map_source_name_; }
  ReinitMode reinit() const { return reinit_; }
  int64_t t_start_ns() const { return t_start_; }
  int64_t t_stop_ns() const { return t_stop_; }
  int64_t ticks() const { return k_; }
  const SemiDenseMap* map() const { return have_map_ ? &map_ : nullptr; }
  const PinholeCamera& camera() const { return rig_.rectified; }
  Representation* em() { return em_.get(); }  // null unless the policy may use it or always_build_em
  // The effective configuration (config.ToYaml() with the sources' options).
  YAML::Node EffectiveConfig() const;

 private:
  Status Feed(int64_t t_ns);
  Status ReadLeftUntil(int64_t t_end_exclusive);

  const Sequence& seq_;
  const TrackerConfig& config_;
  OdometryOptions options_;
  StereoRig rig_;
  std::string map_source_name_;
  ReinitMode reinit_ = ReinitMode::kGroundTruth;
  std::unique_ptr<RepresentationPolicy> policy_;
  std::unique_ptr<Representation> ts_, em_, ts_right_;
  std::unique_ptr<MapSource> map_source_;
  std::unique_ptr<MotionModel> motion_;
  std::vector<Eigen::Vector3d> points_uncompensated_;  // the frame's sample before lag compensation
  std::unique_ptr<Estimator> estimator_;
  DegeneracyAnalyzer analyzer_;
  std::unique_ptr<Tracker> linearizer_;  // tracker.solver lean: first linearisation + lambda in one pass
  std::unique_ptr<EventSource> left_, right_;
  SE3 T_rect_raw_;  // rectified <- raw left camera

  int64_t t_start_ = 0, t_stop_ = 0, dt_tick_ = 0;
  uint64_t every_n_ = 0;       // > 0: event-driven ticks
  bool every_n_grid_ = false;  // every_n checked on the tracking-rate grid (em.every_n_check)
  int64_t k_ = 0, t_last_tick_ = 0;
  EventStream chunk_, pending_left_, recent_left_, recent_right_;
  int64_t read_left_until_ = 0;  // events with t < this have been read from the left source

  SemiDenseMap map_;
  bool have_map_ = false, started_ = false, waiting_ = false;
  SE3 T_world_cam_;  // current pose (rectified left)
  PoseHistory history_;
  Trajectory tracked_rect_;
  bool has_prev_decision_ = false;
  RepresentationKind prev_decision_ = RepresentationKind::kTs;
  uint64_t events_at_last_frame_ = 0;
  Frame frame_;

  double sum_solve_ = 0, sum_iter_ = 0, sum_ts_ = 0, sum_em_ = 0, sum_deg_ = 0, sum_frame_ = 0, sum_map_ = 0;
  int n_solved_ = 0, n_ts_ = 0, n_map_ = 0;
  OdometryResult result_;
};

}  // namespace evtrack
