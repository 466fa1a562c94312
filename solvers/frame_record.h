#pragma once
// FrameRecord: what the tracker did on one frame, one row of frames.csv.
//
// Units: times in ns (t_ns) and milliseconds (*_ms: CPU time of the tracking
// thread, see ThreadCpuMs in solvers/tracker.h); costs are Ceres costs
// (0.5 * sum of robustified squared residuals, residuals in intensity units
// 0..255); lambdas are smallest eigenvalues of J^T J at the INITIAL pose of
// the frame (see solvers/degeneracy.h for the two modes).
#include <cstdint>
#include <ostream>
#include <string>

namespace evtrack {

struct FrameRecord {
  int64_t t_ns = 0;
  std::string representation;  // "ts" or "em": the image the frame was tracked on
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
  double solve_ms = 0.0;    // point sampling + problem construction + Ceres solve
  std::string termination;  // Ceres termination type, or "not_solved"
  bool lost = false;
  std::string lost_reason;  // empty unless lost
};

// CSV: one column per field in the order above, comma separated, a header
// line; strings never contain commas (lost_reason commas become ';').
void WriteFrameCsvHeader(std::ostream& out);
void WriteFrameCsvRow(const FrameRecord& r, std::ostream& out);

}  // namespace evtrack
