#include "solvers/degeneracy.h"

#include <algorithm>
#include <limits>

#include <Eigen/Eigenvalues>
#include <glog/logging.h>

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

void DegeneracyOptions::Read(YamlReader& r) {
  r.Get("esvo_batch_size", &esvo_batch_size);
  r.Finish();
}

bool DegeneracyOptions::Check(std::string* why) const {
  if (esvo_batch_size < 6) {
    *why = "degeneracy.esvo_batch_size must be >= 6 (a 6x6 J^T J needs 6 points), got " +
           std::to_string(esvo_batch_size);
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
  Matrix6d H_batch = Matrix6d::Zero();
  Eigen::Matrix<double, 6, 1> j;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = R * points_ref[i] + t;
    if (p.z() > 1e-9) {
      const double iz = 1.0 / p.z();
      const double u = cam.fx * p.x() * iz + cam.cx, v = cam.fy * p.y() * iz + cam.cy;
      if (image.IsValid(u, v)) {
        double val, gx, gy;
        image.Sample(u, v, &val, &gx, &gy);
        // a = dI/du * du/dp
        const Eigen::Vector3d a(gx * cam.fx * iz, gy * cam.fy * iz,
                                -(gx * cam.fx * p.x() + gy * cam.fy * p.y()) * iz * iz);
        j.head<3>() = a;
        j.tail<3>() = p.cross(a);
        H_batch.triangularView<Eigen::Upper>() += j * j.transpose();
        ++out.points_valid;
      }
    }
    const bool batch_end = (i + 1 <= esvo_end) && ((i + 1) % bs == 0 || i + 1 == esvo_end);
    if (batch_end || i + 1 == n) {
      if (i + 1 <= esvo_end) {
        const Matrix6d He = D * H_batch.selfadjointView<Eigen::Upper>() * D;
        lambda_esvo = std::min(lambda_esvo, LambdaMin(He, nullptr));
      }
      out.H_canonical.triangularView<Eigen::Upper>() += H_batch;
      H_batch.setZero();
    }
  }
  out.lambda_canonical = LambdaMin(out.H_canonical, &out.eigenvector_canonical);
  out.H_canonical.triangularView<Eigen::StrictlyLower>() =
      out.H_canonical.transpose().triangularView<Eigen::StrictlyLower>();
  out.lambda_esvo = n == 0 ? 0.0 : lambda_esvo;
  out.esvo_batches = n == 0 ? 0 : batches;
  return out;
}

}  // namespace evtrack
