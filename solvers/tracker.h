#pragma once
// Tracker: per-frame 3D-2D alignment of a semi-dense map onto a negative
// tracking image (TS or EM), on a chosen pose manifold with a robust loss.
//
// Frames: the map's points are in the WORLD frame; the problem is solved for
// T_cur_ref where ref = the map's reference frame (map.T_world_ref, the
// rectified left camera the map was built in) and cur = the rectified left
// camera at the frame; T_world_cam = T_world_ref * T_cur_ref^-1.
//
// Per frame: the map points that project inside the image mask at the
// initial pose (z > kMinDepth) are the candidates; up to max_points of them
// are drawn at random (partial Fisher-Yates with a splitmix64/mt19937_64
// stream seeded by `seed`: same seed, same sample). Residuals and Jacobians
// are costs/alignment_cost.h's; Ceres Levenberg-Marquardt with an explicit
// dense linear solver, at most max_iterations iterations; or (solver: lean)
// the same Levenberg-Marquardt on the 6x6 normal equations
// (solvers/lean_solver.h), which gives the same solution, iterations and
// FrameRecord fields several times faster; or (solver: esvo_batched) ESVO's
// cheaper scheme of one step per batch of esvo_batch_size points.
//
// Failure (reported, never a silently wrong pose): fewer than
// min_valid_points candidates, or valid points at the solution; fewer than
// min_inlier_fraction of the sampled points are inliers at the solution
// (nothing in the image matches the map); a Ceres failure or a non-finite
// result; a jump from the initial guess larger than max_jump_m / max_jump_deg
// (the rules are solvers/track_judgement.h's, shared with the windowed
// estimators). Then TrackResult::ok = false, lost_reason says why and
// T_cur_ref is the initial guess.
#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/config.h"
#include "core/cpu_time.h"
#include "core/geometry.h"
#include "core/map.h"
#include "core/random.h"
#include "costs/alignment_cost.h"
#include "costs/pose_parameterization.h"
#include "representations/tracking_image.h"
#include "solvers/frame_record.h"
#include "solvers/lean_solver.h"

namespace evtrack {

// The solver behind Tracker::Solve (tracker.solver). To add one: an enum
// value, its name in kTrackerSolverNames (tracker.cc) and its branch in Solve.
enum class TrackerSolver {
  kCeres,        // ceres::Solve on the AlignmentCost residual blocks: the reference, any cost
  kLean,         // solvers/lean_solver.h: the same LM on the 6x6 normal equations, no Ceres machinery
  kEsvoBatched,  // solvers/lean_solver.h: ESVO's scheme, one step per batch of esvo_batch_size points
};
const char* TrackerSolverName(TrackerSolver s);
bool ParseTrackerSolver(const std::string& name, TrackerSolver* s);
std::vector<std::string> TrackerSolverNames();

struct TrackerOptions {
  std::string solver = "ceres";             // ceres | lean | esvo_batched (TrackerSolver)
  int esvo_batch_size = 300;                // points per step of esvo_batched (ESVO: 300)
  std::string parameterization = "cayley";  // se3 | so3xr3 | euler | cayley
  std::string loss = "huber";               // none | huber | cauchy | tukey | softl1 | arctan
  double loss_scale = 50.0;                 // intensity units
  int max_points = 2000;                    // M
  int max_iterations = 10;                  // K
  int points_per_block = 50;
  bool autodiff = false;
  std::string linear_solver = "dense_normal_cholesky";  // | dense_qr
  double function_tolerance = 1e-3;                     // Ceres relative cost decrease (ESVO: 1e-3)
  double parameter_tolerance = 1e-6;                    // Ceres relative step
  double initial_trust_region_radius = 1e4;  // Ceres LM start (Ceres default; damping 1/radius x diag(J^T J))
  int min_valid_points = 100;
  double max_jump_m = 0.1;  // per frame, from the initial guess
  double max_jump_deg = 10.0;
  double inlier_residual = 200.0;     // r <= this at the solution = inlier (on event evidence; blank = 255)
  double min_inlier_fraction = 0.05;  // of the sampled points, at the solution
  std::string motion_model = "constant_velocity";  // solvers/vo/motion_model.h: none (last pose, as ESVO) |
                                                   // constant_velocity | secant_velocity (evtrack's configs)
  // The original's choices (costs/esvo_alignment.h), esvo_batched only:
  std::string loss_weighting = "ceres";  // ceres (residual and Jacobian) | residual_only (the original)
  std::string sampling = "bicubic";      // bicubic (exact derivatives) | bilinear_sobel (the original)
  // Which map points are sampled (solvers/point_selection.h): visible (those
  // inside the image at the initial pose) | whole_map (the original).
  std::string point_pool = "visible";
  // Lost-frame rules (solvers/track_judgement.h): evtrack (jump, inliers,
  // support) | never (the original never rejects a frame; only an
  // impossible or non-finite solve is lost).
  std::string reject = "evtrack";

  template <class Self, class V>
  static void Fields(Self& s, V&& v) {
    v("solver", s.solver);
    v("esvo_batch_size", s.esvo_batch_size);
    v("parameterization", s.parameterization);
    v("loss", s.loss);
    v("loss_scale", s.loss_scale);
    v("max_points", s.max_points);
    v("max_iterations", s.max_iterations);
    v("points_per_block", s.points_per_block);
    v("autodiff", s.autodiff);
    v("linear_solver", s.linear_solver);
    v("function_tolerance", s.function_tolerance);
    v("parameter_tolerance", s.parameter_tolerance);
    v("initial_trust_region_radius", s.initial_trust_region_radius);
    v("min_valid_points", s.min_valid_points);
    v("max_jump_m", s.max_jump_m);
    v("max_jump_deg", s.max_jump_deg);
    v("inlier_residual", s.inlier_residual);
    v("min_inlier_fraction", s.min_inlier_fraction);
    v("motion_model", s.motion_model);
    v("loss_weighting", s.loss_weighting);
    v("sampling", s.sampling);
    v("point_pool", s.point_pool);
    v("reject", s.reject);
  }
  // Reads the keys above, then Finish() and Check(); throws Error naming the file and key.
  void Read(YamlReader& r);
  bool Check(std::string* why) const;  // keys named "tracker.*"
  YAML::Node ToYaml() const { return FieldsToYaml(*this); }
};

struct TrackResult {
  bool ok = false;
  std::string lost_reason;
  SE3 T_cur_ref;       // solution (initial guess if !ok)
  FrameRecord record;  // iterations, costs, point counts, solve_ms, termination, lost
};

class Tracker {
 public:
  // Throws Error if options fail Check().
  explicit Tracker(const TrackerOptions& options);
  ~Tracker();
  const TrackerOptions& options() const { return options_; }
  const PoseParameterization& parameterization() const { return *param_; }

  // Candidates and sample (see above), in the map's reference frame, and
  // T_cur_ref of the initial guess. Returns the number of candidates.
  int SelectPoints(const SemiDenseMap& map, const SE3& T_world_cam_init, const PinholeCamera& cam,
                   const TrackingImage& image, uint64_t seed, std::vector<Eigen::Vector3d>* points_ref,
                   SE3* T_cur_ref_init) const;

  // Solves on the given (already sampled, valid at the initial pose) points.
  // first: optional normal equations at T_cur_ref_init on `image` (lean
  // solver only; ignored by Ceres), e.g. those the degeneracy check used.
  TrackResult Solve(const TrackingImage& image, const PinholeCamera& cam,
                    const std::vector<Eigen::Vector3d>& points_ref, const SE3& T_cur_ref_init,
                    const AlignmentNormalEquations* first = nullptr) const;
  TrackerSolver solver() const { return solver_; }

  // The lean solver's first linearisation at T_cur_ref (this tracker's
  // parameterization and loss), with the unweighted canonical batches of
  // canonical_batch_size points the degeneracy check needs
  // (DegeneracyFromBatches): one pass gives both ("lambda for free"); hand it
  // to Solve as `first`. Only for solver() == kLean (CHECK).
  void Linearize(const TrackingImage& image, const PinholeCamera& cam,
                 const std::vector<Eigen::Vector3d>& points_ref, const SE3& T_cur_ref,
                 int canonical_batch_size, AlignmentNormalEquations* out) const;

  // SelectPoints + Solve. *T_world_cam is the tracked pose (initial guess if lost).
  TrackResult Track(const TrackingImage& image, const SemiDenseMap& map, const SE3& T_world_cam_init,
                    const PinholeCamera& cam, uint64_t seed, SE3* T_world_cam) const;

 private:
  TrackerOptions options_;
  std::unique_ptr<PoseParameterization> param_;
  std::unique_ptr<ceres::LossFunction> loss_;
  TrackerSolver solver_ = TrackerSolver::kCeres;
};

// One Levenberg-Marquardt solve of a tracker's problem, Ceres or lean, set
// from the tracker options (max_iterations, parameter_tolerance, gradient
// tolerance 1e-12, initial_trust_region_radius; Ceres also linear_solver)
// with `function_tolerance` given (the sliding window divides the option by
// its frame count); the lean options' inlier_residual is left unset. The
// result (iterations, initial / final cost, termination) goes into *rec;
// false for a solver failure (FAILURE, USER_FAILURE), *why = "solver
// failure: " + Ceres' message. Used by Tracker::Solve and
// solvers/window/sliding_window.cc.
LeanSolverOptions LeanOptionsFromTracker(const TrackerOptions& options, double function_tolerance);
bool SolveCeresProblem(const TrackerOptions& options, double function_tolerance, ceres::Problem* problem,
                       FrameRecord* rec, std::string* why);
bool RecordLeanSolve(const LeanSolverSummary& summary, FrameRecord* rec, std::string* why);

// Counts points valid (inside the mask, z > kMinDepth) and inliers
// (valid and residual <= inlier_residual) at T_cur_ref.
void CountValidInliers(const TrackingImage& image, const PinholeCamera& cam,
                       const std::vector<Eigen::Vector3d>& points_ref, const SE3& T_cur_ref,
                       double inlier_residual, int* valid, int* inliers);

}  // namespace evtrack
