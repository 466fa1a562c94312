#pragma once
// FrameRecord: what the odometry did on one frame, one row of frames.csv.
//
// Units: times in ns (t_ns) and milliseconds (*_ms: CPU time of the tracking
// thread, core/cpu_time.h); costs are Ceres costs (0.5 * sum of robustified
// squared residuals, residuals in intensity units 0..255); lambdas are
// smallest eigenvalues of J^T J at the INITIAL pose of the frame (see
// solvers/degeneracy.h for the two modes).
//
// frames.csv has ONE schema, FrameCsvColumns(): the writer emits every column
// in that order, the reader (ReadFramesCsv, used by the sweep tables and the
// tests) finds every column by name, and a missing column, a short row or a
// malformed cell is an error naming the file, the line and the column, never
// a silent 0. Column names are the field names below, except t_ns -> "t"
// (seconds, 9 decimals) and T_world_cam -> tx,ty,tz,qx,qy,qz,qw.
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/status.h"
#include "core/trajectory.h"

namespace evtrack {

struct FrameRecord {
  int64_t t_ns = 0;
  std::string representation;  // "ts" or "em": the image the frame was tracked on ("" if not solved)
  std::string lambda_mode;     // mode of `lambda`: "esvo" or "canonical"
  double lambda = 0.0;         // in the policy's mode
  double lambda_canonical = 0.0;
  double lambda_esvo = 0.0;
  int iterations = 0;
  double cost_initial = 0.0;
  double cost_final = 0.0;
  int points_map = 0;        // points in the current map
  int points_sampled = 0;    // sampled points (valid at the initial pose)
  int points_valid = 0;      // inside the image mask at the final pose
  int points_inlier = 0;     // valid and |residual| <= inlier threshold at the final pose
  double ts_build_ms = 0.0;  // 0 when not built this frame
  double em_build_ms = 0.0;
  double degeneracy_ms = 0.0;
  double solve_ms = 0.0;     // point sampling + problem construction + solve
  bool map_updated = false;  // the map source replaced the map at this frame
  double map_ms = 0.0;       // the map source's work at this frame (0 if none)
  std::string termination;   // solver termination type, or "not_solved"
  bool lost = false;
  std::string lost_reason;  // empty unless lost
  // The pose reported for the frame: T_world_leftcam of the RAW left camera,
  // the estimate if tracked, the held pose (last estimate or restart pose)
  // if lost, stamped `stamp_ns` (the tracking image's t_ns, e.g. an EM's
  // window middle; t_ns when no image was built). trajectory.txt holds only
  // the tracked frames' poses.
  int64_t stamp_ns = 0;
  SE3 T_world_cam;
};

// Every recorded frame's reported pose as a trajectory (sorted by stamp, a
// repeated stamp kept once): the input of the all-frames ATE, which shows a
// trial that drifts after a loss instead of hiding it behind a restart.
Trajectory ReportedTrajectory(const std::vector<FrameRecord>& frames);

// Header and rows (comma separated; strings never contain commas: ',' -> ';').
void WriteFrameCsvHeader(std::ostream& out);
void WriteFrameCsvRow(const FrameRecord& r, std::ostream& out);
// The column names, in order.
const std::vector<std::string>& FrameCsvColumns();

// Reads frames.csv written by WriteFrameCsv*; every column of the schema is
// required (extra columns are ignored).
Status ReadFramesCsv(const std::string& path, std::vector<FrameRecord>* frames);

}  // namespace evtrack
