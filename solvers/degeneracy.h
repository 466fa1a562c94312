#pragma once
// DegeneracyAnalyzer: how well a tracking image constrains the 6-DoF pose,
// evaluated BEFORE optimisation, at the initial pose T_cur_ref.
//
// Per map point p_ref (reference frame), p = T_cur_ref * p_ref, pixel
// u = pi(p) with the distortion-free (rectified) camera, residual
// r = Ibar(u) (bicubic, intensity units 0..255). Points behind the camera or
// outside the image mask contribute nothing (zero Jacobian, as in the cost).
//
// Two modes:
//  * canonical: J is d r / d xi in the CANONICAL tangent of core/geometry.h
//    (left perturbation Exp(xi) * T_cur_ref, xi = [rho (m); phi (rad)]);
//    lambda_canonical = lambda_min(J^T J) over ALL points, with its unit
//    eigenvector (the least constrained direction, [rho; phi] order).
//  * esvo: reproduces the reference (ESVO + the seed, ESVO_NOTES.md) so that
//    published thresholds (lambda_th = 10 .. 400, 31 by default) transfer:
//    tangent = left-composed Cayley increment plus translation, whose
//    Jacobian at zero increment is J_c = J_canonical * diag(1,1,1, 2,2,2)
//    (R(c) ~ I + 2[c]x), J unweighted (no robust loss), H = J^T J / 255^2,
//    points taken in the given order in consecutive batches of
//    `esvo_batch_size` (a trailing partial batch is dropped, as in ESVO,
//    unless there is less than one full batch), lambda_esvo = minimum over
//    batches of lambda_min(H_batch).
//  * esvo_literal: the original's own computation (ESVO_extension
//    RegProblemSolverLM.cpp, evalDegeneracy, and RegProblemLM.cpp, df):
//    J rows of costs/esvo_alignment.h with the original's sampling (Sobel/8
//    gradient of the negative image, bilinear, small-motion projection
//    Jacobian at p_ref; increment on T_ref_cur), unweighted, H = J^T J / 255^2
//    over max(n / esvo_batch_size, 1) batches; per-batch minimum eigenvalues
//    in esvo_literal_batch_minima. The frame is degenerate iff a batch is
//    below lambda_th, i.e. iff lambda_esvo_literal_min < lambda_th (what a
//    policy thresholds); the value the original LOGS is the MAXIMUM of the
//    per-batch minima up to the first degenerate batch
//    (EsvoLiteralReportedLambda), which is what frames.csv reports.
// Eigenvalues of a 6x6 symmetric matrix via Eigen's SelfAdjointEigenSolver.
//
// The per-point terms are those of the alignment cost's first linearisation
// (costs/alignment_cost.h, LinearizeAlignment with canonical batches): the
// lean tracker computes them while it forms its first normal equations, and
// DegeneracyFromBatches turns them into the result without a second pass
// ("lambda for free"); Analyze is the stand-alone pass over the same code.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/config.h"
#include "core/geometry.h"
#include "costs/pose_parameterization.h"
#include "representations/tracking_image.h"

namespace evtrack {

enum class LambdaMode { kCanonical, kEsvo, kEsvoLiteral };
const char* LambdaModeName(LambdaMode m);
bool ParseLambdaMode(const std::string& name, LambdaMode* m);  // canonical|esvo|esvo_literal

struct DegeneracyOptions {
  int esvo_batch_size = 300;

  template <class Self, class V>
  static void Fields(Self& s, V&& v) {
    v("esvo_batch_size", s.esvo_batch_size);
  }
  void Read(YamlReader& r) { ReadFields(r, this); }
  bool Check(std::string* why) const;
  YAML::Node ToYaml() const { return FieldsToYaml(*this); }
};

struct DegeneracyResult {
  double lambda_canonical = 0.0;
  Vector6d eigenvector_canonical = Vector6d::Zero();  // unit, [rho; phi]
  Matrix6d H_canonical = Matrix6d::Zero();            // J^T J over all points
  double lambda_esvo = 0.0;
  int esvo_batches = 0;
  int points_valid = 0;  // points that contributed (in the mask, z > 0)
  // esvo_literal only (DegeneracyAnalyzer::AnalyzeEsvoLiteral): per-batch
  // minimum eigenvalues and their minimum.
  std::vector<double> esvo_literal_batch_minima;
  double lambda_esvo_literal_min = 0.0;
  double Lambda(LambdaMode m) const {
    return m == LambdaMode::kEsvo
               ? lambda_esvo
               : (m == LambdaMode::kEsvoLiteral ? lambda_esvo_literal_min : lambda_canonical);
  }
};

// The result from UNWEIGHTED canonical J^T J partial sums over consecutive
// batches of batch_size points (the last may be partial), n_points points in
// all, points_valid of them inside the mask (AlignmentNormalEquations).
DegeneracyResult DegeneracyFromBatches(const std::vector<Matrix6d>& H_canonical_batches, int batch_size,
                                       int n_points, int points_valid);

// The lambda the original logs: max of minima[0..b] where b is the first
// batch below `threshold` (the last batch if none is).
double EsvoLiteralReportedLambda(const std::vector<double>& minima, double threshold);

class DegeneracyAnalyzer {
 public:
  explicit DegeneracyAnalyzer(const DegeneracyOptions& options = DegeneracyOptions());
  // cam: the rectified (distortion-free) camera of the image.
  DegeneracyResult Analyze(const TrackingImage& image, const PinholeCamera& cam,
                           const std::vector<Eigen::Vector3d>& points_ref, const SE3& T_cur_ref) const;

  // Fills out->esvo_literal_batch_minima and lambda_esvo_literal_min (the
  // rest of *out untouched).
  void AnalyzeEsvoLiteral(const TrackingImage& image, const PinholeCamera& cam,
                          const std::vector<Eigen::Vector3d>& points_ref, const SE3& T_cur_ref,
                          DegeneracyResult* out) const;

  int batch_size() const { return options_.esvo_batch_size; }

 private:
  DegeneracyOptions options_;
  std::unique_ptr<PoseParameterization> se3_;  // to evaluate at an SE3
};

}  // namespace evtrack
