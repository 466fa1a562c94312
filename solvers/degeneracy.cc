#include "solvers/degeneracy.h"

#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/projection.h"

namespace evtrack {

const char* LambdaModeName(LambdaMode m) { return m == LambdaMode::kEsvo ? "esvo" : "canonical"; }

bool ParseLambdaMode(const std::string& name, LambdaMode* m) {
  if (name == "esvo") {
    *m = LambdaMode::kEsvo;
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

DegeneracyResult DegeneracyAnalyzer::Analyze(const TrackingImage& image, const PinholeCamera& cam,
                                             const std::vector<Eigen::Vector3d>& points_ref,
                                             const SE3& T_cur_ref) const {
  DegeneracyResult out;
  const Eigen::Matrix3d R = T_cur_ref.rotation();
  const Eigen::Vector3d t = T_cur_ref.translation();
  const int n = static_cast<int>(points_ref.size());
  const int bs = options_.esvo_batch_size;
  const int full_batches = n / bs;
  const int batches = std::max(1, full_batches);
  // Points beyond the last full batch only count in the canonical H.
  const int esvo_end = full_batches >= 1 ? full_batches * bs : n;
  // ESVO scaling: rotation columns x2 (Cayley), then / 255^2.
  Vector6d d;
  d << 1, 1, 1, 2, 2, 2;
  const Matrix6d D = (d / 255.0).asDiagonal();
  double lambda_esvo = std::numeric_limits<double>::infinity();
  // Upper triangle of the batch's J^T J, 21 entries, row-major.
  double hb[21] = {0};
  double hc[21] = {0};
  auto to_matrix = [](const double* h, Matrix6d* H) {
    int k = 0;
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c) (*H)(r, c) = (*H)(c, r) = h[k++];
  };
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = R * points_ref[i] + t;
    double u, v;
    if (ProjectRectified(cam, p, &u, &v)) {
      if (image.IsValid(u, v)) {
        double val, gx, gy;
        image.Sample(u, v, &val, &gx, &gy);
        if (val > 255.0) gx = gy = 0.0;  // clamped like the cost (Catmull-Rom overshoot)
        // a = dI/dp (translation part); rotation part p x a.
        const Eigen::Vector3d a = PullBackImageGradient(cam, p, gx, gy);
        const double a0 = a.x(), a1 = a.y(), a2 = a.z();
        const double j[6] = {
            a0, a1, a2, p.y() * a2 - p.z() * a1, p.z() * a0 - p.x() * a2, p.x() * a1 - p.y() * a0};
        int k = 0;
        for (int r = 0; r < 6; ++r)
          for (int c = r; c < 6; ++c) hb[k++] += j[r] * j[c];
        ++out.points_valid;
      }
    }
    const bool batch_end = (i + 1 <= esvo_end) && ((i + 1) % bs == 0 || i + 1 == esvo_end);
    if (batch_end || i + 1 == n) {
      if (i + 1 <= esvo_end) {
        Matrix6d H;
        to_matrix(hb, &H);
        const Matrix6d He = D * H * D;
        lambda_esvo = std::min(lambda_esvo, LambdaMin(He, nullptr));
      }
      for (int k = 0; k < 21; ++k) {
        hc[k] += hb[k];
        hb[k] = 0.0;
      }
    }
  }
  to_matrix(hc, &out.H_canonical);
  out.lambda_canonical = LambdaMin(out.H_canonical, &out.eigenvector_canonical);
  out.lambda_esvo = n == 0 ? 0.0 : lambda_esvo;
  out.esvo_batches = n == 0 ? 0 : batches;
  return out;
}

}  // namespace evtrack
