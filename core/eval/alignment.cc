#include "core/eval/alignment.h"

#include <Eigen/SVD>
#include <cmath>

namespace evtrack {

bool ParseAlignmentMethod(const std::string& name, AlignmentMethod* method) {
  if (name == "se3") {
    *method = AlignmentMethod::kSe3;
  } else if (name == "sim3") {
    *method = AlignmentMethod::kSim3;
  } else if (name == "posyaw") {
    *method = AlignmentMethod::kPosYaw;
  } else if (name == "none") {
    *method = AlignmentMethod::kNone;
  } else {
    return false;
  }
  return true;
}

const char* AlignmentMethodName(AlignmentMethod method) {
  switch (method) {
    case AlignmentMethod::kSe3:
      return "se3";
    case AlignmentMethod::kSim3:
      return "sim3";
    case AlignmentMethod::kPosYaw:
      return "posyaw";
    case AlignmentMethod::kNone:
      return "none";
  }
  return "?";
}

Status UmeyamaAlignment(const std::vector<Eigen::Vector3d>& model, const std::vector<Eigen::Vector3d>& data,
                        bool known_scale, bool yaw_only, Similarity3* out) {
  if (model.size() != data.size())
    return Status::Error("alignment: " + std::to_string(model.size()) + " ground-truth positions but " +
                         std::to_string(data.size()) + " estimated ones");
  const size_t n = model.size();
  if (n < 2) return Status::Error("alignment: needs at least 2 matched positions, got " + std::to_string(n));
  Eigen::Vector3d mu_m = Eigen::Vector3d::Zero(), mu_d = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    mu_m += model[i];
    mu_d += data[i];
  }
  mu_m /= static_cast<double>(n);
  mu_d /= static_cast<double>(n);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();  // (1/n) sum (m - mu_m)(d - mu_d)^T
  double sigma2 = 0;                            // (1/n) sum |d - mu_d|^2
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d m = model[i] - mu_m, d = data[i] - mu_d;
    C += m * d.transpose();
    sigma2 += d.squaredNorm();
  }
  C /= static_cast<double>(n);
  sigma2 /= static_cast<double>(n);

  Eigen::JacobiSVD<Eigen::Matrix3d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;
  Similarity3 r;
  if (yaw_only) {
    // Maximise trace(Rz(theta) * sum d m^T) = cos(theta) B + sin(theta) A.
    const Eigen::Matrix3d M = C.transpose();
    const double A = M(0, 1) - M(1, 0);
    const double B = M(0, 0) + M(1, 1);
    const double theta = std::atan2(A, B);
    r.R = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  } else {
    r.R = svd.matrixU() * S * svd.matrixV().transpose();
  }
  if (known_scale) {
    r.scale = 1.0;
  } else {
    if (!(sigma2 > 1e-300))
      return Status::Error("alignment: sim3 needs estimated positions that are not all equal");
    const Eigen::Vector3d D = svd.singularValues();
    r.scale = (D.asDiagonal() * S).trace() / sigma2;
    if (!(r.scale > 0) || !std::isfinite(r.scale))
      return Status::Error("alignment: sim3 found a non-positive scale (degenerate geometry)");
  }
  r.t = mu_m - r.scale * (r.R * mu_d);
  *out = r;
  return Status::Ok();
}

Status AlignPositions(AlignmentMethod method, const std::vector<Eigen::Vector3d>& p_gt,
                      const std::vector<Eigen::Vector3d>& p_est, Similarity3* out) {
  switch (method) {
    case AlignmentMethod::kNone:
      *out = Similarity3();
      return Status::Ok();
    case AlignmentMethod::kSe3:
      return UmeyamaAlignment(p_gt, p_est, true, false, out);
    case AlignmentMethod::kSim3:
      return UmeyamaAlignment(p_gt, p_est, false, false, out);
    case AlignmentMethod::kPosYaw:
      return UmeyamaAlignment(p_gt, p_est, true, true, out);
  }
  return Status::Error("alignment: unknown method");
}

Status AlignedTranslationRmse(AlignmentMethod method, const std::vector<Eigen::Vector3d>& p_gt,
                              const std::vector<Eigen::Vector3d>& p_est, Similarity3* alignment,
                              double* rmse_m) {
  EVTRACK_RETURN_IF_ERROR(AlignPositions(method, p_gt, p_est, alignment));
  double sum2 = 0;
  for (size_t i = 0; i < p_gt.size(); ++i) sum2 += (p_gt[i] - alignment->Apply(p_est[i])).squaredNorm();
  *rmse_m = p_gt.empty() ? 0.0 : std::sqrt(sum2 / static_cast<double>(p_gt.size()));
  return Status::Ok();
}

}  // namespace evtrack
