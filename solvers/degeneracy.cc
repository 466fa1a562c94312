#include "solvers/degeneracy.h"

#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "costs/alignment_cost.h"
#include "costs/esvo_alignment.h"

namespace evtrack {

const char* LambdaModeName(LambdaMode m) {
  return m == LambdaMode::kEsvo ? "esvo" : (m == LambdaMode::kEsvoLiteral ? "esvo_literal" : "canonical");
}

bool ParseLambdaMode(const std::string& name, LambdaMode* m) {
  if (name == "esvo") {
    *m = LambdaMode::kEsvo;
    return true;
  }
  if (name == "esvo_literal") {
    *m = LambdaMode::kEsvoLiteral;
    return true;
  }
  if (name == "canonical") {
    *m = LambdaMode::kCanonical;
    return true;
  }
  return false;
}

bool DegeneracyOptions::Check(std::string* why) const {
  if (esvo_batch_size < 6) {
    *why = KeyError("degeneracy.esvo_batch_size",
                    "must be >= 6 (a 6x6 J^T J needs 6 points), got " + std::to_string(esvo_batch_size));
    return false;
  }
  return true;
}

DegeneracyAnalyzer::DegeneracyAnalyzer(const DegeneracyOptions& options) : options_(options) {
  std::string why;
  CHECK(options_.Check(&why)) << why;
  se3_ = CreatePoseParameterization("se3");
}

namespace {
// Symmetric from upper triangle, smallest eigenvalue (and optionally its vector).
double LambdaMin(Matrix6d H, Vector6d* v) {
  H.triangularView<Eigen::StrictlyLower>() = H.transpose().triangularView<Eigen::StrictlyLower>();
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(H, v ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  if (v) *v = es.eigenvectors().col(0);
  return es.eigenvalues()(0);
}
}  // namespace

DegeneracyResult DegeneracyFromBatches(const std::vector<Matrix6d>& batches, int bs, int n,
                                       int points_valid) {
  DegeneracyResult out;
  out.points_valid = points_valid;
  if (n == 0) return out;
  // ESVO drops a trailing partial batch unless there is less than one full batch.
  const int full_batches = n / bs;
  const int esvo_batches = std::max(1, full_batches);
  CHECK_GE(static_cast<int>(batches.size()), esvo_batches);
  // ESVO scaling: rotation columns x2 (Cayley), then / 255^2.
  Vector6d d;
  d << 1, 1, 1, 2, 2, 2;
  const Matrix6d D = (d / 255.0).asDiagonal();
  double lambda_esvo = std::numeric_limits<double>::infinity();
  for (size_t b = 0; b < batches.size(); ++b) {
    out.H_canonical += batches[b];
    if (static_cast<int>(b) < esvo_batches)
      lambda_esvo = std::min(lambda_esvo, LambdaMin(D * batches[b] * D, nullptr));
  }
  out.lambda_canonical = LambdaMin(out.H_canonical, &out.eigenvector_canonical);
  out.lambda_esvo = lambda_esvo;
  out.esvo_batches = esvo_batches;
  return out;
}

DegeneracyResult DegeneracyAnalyzer::Analyze(const TrackingImage& image, const PinholeCamera& cam,
                                             const std::vector<Eigen::Vector3d>& points_ref,
                                             const SE3& T_cur_ref) const {
  double x[7];
  se3_->FromPose(T_cur_ref, x);
  AlignmentNormalEquations ne;
  LinearizeAlignment(image, cam, points_ref, *se3_, nullptr, x, true, options_.esvo_batch_size, &ne);
  return DegeneracyFromBatches(ne.H_canonical_batches, options_.esvo_batch_size,
                               static_cast<int>(points_ref.size()), ne.points_valid);
}

double EsvoLiteralReportedLambda(const std::vector<double>& minima, double threshold) {
  double lambda = 0.0;  // the original starts from 0
  for (double m : minima) {
    lambda = std::max(lambda, m);
    if (m < threshold) break;
  }
  return lambda;
}

void DegeneracyAnalyzer::AnalyzeEsvoLiteral(const TrackingImage& image, const PinholeCamera& cam,
                                            const std::vector<Eigen::Vector3d>& points_ref,
                                            const SE3& T_cur_ref, DegeneracyResult* out) const {
  out->esvo_literal_batch_minima.clear();
  out->lambda_esvo_literal_min = 0.0;
  const int n = static_cast<int>(points_ref.size());
  if (n == 0) return;
  const EsvoSobelImage sobel(image);
  const SE3 T_ref_cur = T_cur_ref.inverse();
  const int bs = options_.esvo_batch_size;
  const int n_batches = std::max(n / bs, 1);
  double lowest = std::numeric_limits<double>::infinity();
  for (int b = 0; b < n_batches; ++b) {
    Matrix6d H = Matrix6d::Zero();
    double row[6], r;
    for (int i = b * bs; i < std::min((b + 1) * bs, n); ++i) {
      EsvoResidualAndRow(image, &sobel, cam, points_ref[i], T_ref_cur, &r, row);
      const Eigen::Map<const Vector6d> J(row);
      H.noalias() += J * J.transpose();
    }
    const double m = LambdaMin(H / 65025.0, nullptr);
    out->esvo_literal_batch_minima.push_back(m);
    lowest = std::min(lowest, m);
  }
  out->lambda_esvo_literal_min = lowest;
}

}  // namespace evtrack
