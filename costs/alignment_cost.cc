#include "costs/alignment_cost.h"

#include <ceres/sized_cost_function.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "costs/alignment_cost_internal.h"

namespace evtrack {

namespace {

// Residual of the camera-frame point p and, if dr_dp != null, dr/dp (zero when
// invalid). Returns false for a point behind the camera / outside the mask.
inline bool PointResidual(const TrackingImage& image, const PinholeCamera& cam, const Eigen::Vector3d& p,
                          double* r, Eigen::Vector3d* dr_dp) {
  double u, v;
  if (!ProjectRectified(cam, p, &u, &v) || !image.IsValid(u, v)) {
    *r = kBlankResidual;
    if (dr_dp) dr_dp->setZero();
    return false;
  }
  double val, gu = 0.0, gv = 0.0;
  if (dr_dp != nullptr) {
    image.Sample(u, v, &val, &gu, &gv);
  } else {
    image.Sample(u, v, &val, nullptr, nullptr);
  }
  if (val > kBlankResidual) {  // Catmull-Rom overshoot next to a step
    val = kBlankResidual;
    gu = gv = 0.0;
  }
  *r = val;
  if (dr_dp) *dr_dp = PullBackImageGradient(cam, p, gu, gv);
  return true;
}

// Residuals of points[0..n) at ambient x, and (if J != null) the n x A
// row-major ambient Jacobian.
void EvaluatePoints(const TrackingImage& image, const PinholeCamera& cam, const PoseParameterization& param,
                    const Eigen::Vector3d* points, int n, const double* x, double* residuals, double* J) {
  const int rs = param.rotation_size();
  const int A = rs + 3;
  Eigen::Matrix3d R, dR[4];
  param.Rotation(x, &R, J != nullptr ? dR : nullptr);
  const Eigen::Map<const Eigen::Vector3d> t(x + rs);
  Eigen::Vector3d w;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& p_ref = points[i];
    const Eigen::Vector3d p = R * p_ref + t;
    if (J == nullptr) {
      PointResidual(image, cam, p, residuals + i, nullptr);
      continue;
    }
    double* row = J + static_cast<size_t>(i) * A;
    if (!PointResidual(image, cam, p, residuals + i, &w)) {
      std::fill(row, row + A, 0.0);
      continue;
    }
    for (int k = 0; k < rs; ++k) row[k] = w.dot(dR[k] * p_ref);
    row[rs] = w.x();
    row[rs + 1] = w.y();
    row[rs + 2] = w.z();
  }
}

template <int kAmbient>
class AlignmentPointCost final : public ceres::SizedCostFunction<1, kAmbient> {
 public:
  AlignmentPointCost(const TrackingImage& image, const PinholeCamera& cam, const Eigen::Vector3d* point,
                     const PoseParameterization& param)
      : image_(image), cam_(cam), point_(point), param_(param) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    EvaluatePoints(image_, cam_, param_, point_, 1, parameters[0], residuals,
                   jacobians != nullptr ? jacobians[0] : nullptr);
    return true;
  }

 private:
  const TrackingImage& image_;
  const PinholeCamera& cam_;
  const Eigen::Vector3d* point_;
  const PoseParameterization& param_;
};

// A block of n points. Every evaluation samples values AND derivatives and
// keeps them with the pose x they belong to, so that the Jacobian evaluation
// Ceres makes after accepting a step (at the candidate it has just evaluated
// residuals at) reuses them: one pass over the image per LM iteration instead
// of two. Ceres never evaluates one residual block from two threads at once.
class AlignmentBlockCost final : public ceres::CostFunction {
 public:
  AlignmentBlockCost(const TrackingImage& image, const PinholeCamera& cam, const Eigen::Vector3d* points,
                     int n, const PoseParameterization& param)
      : image_(image), cam_(cam), points_(points), n_(n), param_(param), r_(n), w_(n), ok_(n) {
    set_num_residuals(n);
    mutable_parameter_block_sizes()->push_back(param.ambient_size());
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const int rs = param_.rotation_size();
    const int A = rs + 3;
    if (!(cached_ && std::equal(x, x + A, cached_x_))) {
      Eigen::Matrix3d R;
      param_.Rotation(x, &R, nullptr);
      const Eigen::Map<const Eigen::Vector3d> t(x + rs);
      for (int i = 0; i < n_; ++i) ok_[i] = PointResidual(image_, cam_, R * points_[i] + t, &r_[i], &w_[i]);
      std::copy(x, x + A, cached_x_);
      cached_ = true;
    }
    std::copy(r_.begin(), r_.end(), residuals);
    if (jacobians == nullptr || jacobians[0] == nullptr) return true;
    Eigen::Matrix3d R, dR[4];
    param_.Rotation(x, &R, dR);
    for (int i = 0; i < n_; ++i) {
      double* row = jacobians[0] + static_cast<size_t>(i) * A;
      if (!ok_[i]) {
        std::fill(row, row + A, 0.0);
        continue;
      }
      const Eigen::Vector3d& w = w_[i];
      for (int k = 0; k < rs; ++k) row[k] = w.dot(dR[k] * points_[i]);
      row[rs] = w.x();
      row[rs + 1] = w.y();
      row[rs + 2] = w.z();
    }
    return true;
  }

 private:
  const TrackingImage& image_;
  const PinholeCamera& cam_;
  const Eigen::Vector3d* points_;
  const int n_;
  const PoseParameterization& param_;
  mutable bool cached_ = false;
  mutable double cached_x_[7] = {};
  mutable std::vector<double> r_;
  mutable std::vector<Eigen::Vector3d> w_;
  mutable std::vector<uint8_t> ok_;
};

class PerPointLossCost;

// Block-level loss whose value is the sum of the per-point losses the block
// just applied (rho' = 1, rho'' = 0: Ceres' Corrector leaves the already
// corrected residuals and Jacobians unchanged). Relies on Ceres calling a
// block's loss right after its cost function, on the same residuals
// (ResidualBlock::Evaluate), which the squared-norm check below verifies.
class PassThroughLoss final : public ceres::LossFunction {
 public:
  explicit PassThroughLoss(const PerPointLossCost* owner) : owner_(owner) {}
  void Evaluate(double sq_norm, double rho[3]) const override;

 private:
  const PerPointLossCost* owner_;
};

// Applies `loss` to each residual of `raw` exactly as Ceres' Corrector does.
class PerPointLossCost final : public ceres::CostFunction {
 public:
  PerPointLossCost(std::unique_ptr<ceres::CostFunction> raw, const ceres::LossFunction* loss)
      : raw_(std::move(raw)), loss_(loss), pass_through_(this) {
    set_num_residuals(raw_->num_residuals());
    *mutable_parameter_block_sizes() = raw_->parameter_block_sizes();
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    if (!raw_->Evaluate(parameters, residuals, jacobians)) return false;
    const int n = num_residuals();
    const int A = parameter_block_sizes()[0];
    double* J = jacobians != nullptr ? jacobians[0] : nullptr;
    double robust = 0.0, sq = 0.0;
    for (int i = 0; i < n; ++i) {
      robust += internal::CorrectResidual(*loss_, residuals + i,
                                          J != nullptr ? J + static_cast<size_t>(i) * A : nullptr, A);
      sq += residuals[i] * residuals[i];
    }
    robust_sum_ = robust;
    sq_sum_ = sq;
    return true;
  }
  ceres::LossFunction* pass_through() { return &pass_through_; }

 private:
  friend class PassThroughLoss;
  std::unique_ptr<ceres::CostFunction> raw_;
  const ceres::LossFunction* loss_;
  PassThroughLoss pass_through_;
  mutable double robust_sum_ = 0.0;
  mutable double sq_sum_ = 0.0;
};

void PassThroughLoss::Evaluate(double sq_norm, double rho[3]) const {
  CHECK_LE(std::abs(sq_norm - owner_->sq_sum_), 1e-9 * std::max(1.0, sq_norm))
      << "PassThroughLoss evaluated on residuals its block did not just compute";
  rho[0] = owner_->robust_sum_;
  rho[1] = 1.0;
  rho[2] = 0.0;
}

}  // namespace

namespace internal {

ceres::CostFunction* CreateAnalyticAlignmentCost(const TrackingImage& image, const PinholeCamera& cam,
                                                 const Eigen::Vector3d* points, int n,
                                                 const PoseParameterization& param) {
  if (n == 1 && param.ambient_size() == 7) return new AlignmentPointCost<7>(image, cam, points, param);
  if (n == 1 && param.ambient_size() == 6) return new AlignmentPointCost<6>(image, cam, points, param);
  return new AlignmentBlockCost(image, cam, points, n, param);
}

double CorrectResidual(const ceres::LossFunction& loss, double* r, double* J, int cols) {
  const double s = (*r) * (*r);
  double rho[3];
  loss.Evaluate(s, rho);
  const double sqrt_rho1 = std::sqrt(rho[1]);
  double r_scale = sqrt_rho1, j_scale = sqrt_rho1;
  if (s != 0.0 && rho[2] > 0.0) {
    const double alpha = 1.0 - std::sqrt(1.0 + 2.0 * s * rho[2] / rho[1]);
    r_scale = sqrt_rho1 / (1.0 - alpha);
    j_scale = sqrt_rho1 * (1.0 - alpha);
  }
  if (J != nullptr) {
    for (int j = 0; j < cols; ++j) J[j] *= j_scale;
  }
  *r *= r_scale;
  return rho[0];
}

}  // namespace internal

bool AlignmentCostOptions::Check(std::string* why) const {
  if (points_per_block < 1) {
    if (why) *why = "points_per_block must be >= 1, got " + std::to_string(points_per_block);
    return false;
  }
  return true;
}

ceres::Problem::Options AlignmentProblemOptions() {
  ceres::Problem::Options o;
  o.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  o.enable_fast_removal = false;
  return o;
}

ceres::Solver::Options AlignmentSolverOptions(int max_iterations) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  o.dense_linear_algebra_library_type = ceres::EIGEN;
  o.max_num_iterations = max_iterations;
  o.num_threads = 1;
  o.minimizer_progress_to_stdout = false;
  o.logging_type = ceres::SILENT;
  return o;
}

int AddAlignmentResiduals(const TrackingImage& image, const PinholeCamera& cam,
                          const std::vector<Eigen::Vector3d>& points_ref, const PoseParameterization& param,
                          const ceres::LossFunction* loss, const AlignmentCostOptions& options, double* x,
                          ceres::Problem* problem) {
  std::string why;
  CHECK(options.Check(&why)) << why;
  CHECK(problem != nullptr && x != nullptr);
  problem->AddParameterBlock(x, param.ambient_size(), param.manifold());
  const int N = static_cast<int>(points_ref.size());
  const int per = options.points_per_block;
  int blocks = 0;
  for (int begin = 0; begin < N; begin += per) {
    const int n = std::min(per, N - begin);
    const Eigen::Vector3d* pts = points_ref.data() + begin;
    ceres::CostFunction* raw = options.autodiff
                                   ? internal::CreateAutodiffAlignmentCost(image, cam, pts, n, param)
                                   : internal::CreateAnalyticAlignmentCost(image, cam, pts, n, param);
    if (loss == nullptr) {
      problem->AddResidualBlock(raw, nullptr, x);
    } else if (per == 1) {
      // Ceres applies the loss; the problem must not own it (AlignmentProblemOptions).
      problem->AddResidualBlock(raw, const_cast<ceres::LossFunction*>(loss), x);
    } else {
      auto* cost = new PerPointLossCost(std::unique_ptr<ceres::CostFunction>(raw), loss);
      problem->AddResidualBlock(cost, cost->pass_through(), x);
    }
    ++blocks;
  }
  return blocks;
}

void EvaluateAlignment(const TrackingImage& image, const PinholeCamera& cam,
                       const std::vector<Eigen::Vector3d>& points_ref, const SE3& T_cur_ref,
                       Eigen::VectorXd* residuals, Eigen::Matrix<double, Eigen::Dynamic, 6>* J_canonical,
                       std::vector<uint8_t>* valid) {
  const int N = static_cast<int>(points_ref.size());
  if (residuals) residuals->resize(N);
  if (J_canonical) J_canonical->resize(N, 6);
  if (valid) valid->assign(N, 0);
  const Eigen::Matrix3d R = T_cur_ref.rotation();
  const Eigen::Vector3d& t = T_cur_ref.translation();
  Eigen::Vector3d w;
  for (int i = 0; i < N; ++i) {
    const Eigen::Vector3d p = R * points_ref[i] + t;
    double r;
    const bool ok = PointResidual(image, cam, p, &r, J_canonical ? &w : nullptr);
    if (residuals) (*residuals)[i] = r;
    if (valid) (*valid)[i] = ok ? 1 : 0;
    if (J_canonical && !ok) {
      J_canonical->row(i).setZero();  // also for a non-finite p
    } else if (J_canonical) {
      // dp/dxi = [I, -[p]x]  =>  dr/dxi = [w^T, (p x w)^T].
      J_canonical->row(i).head<3>() = w.transpose();
      J_canonical->row(i).tail<3>() = p.cross(w).transpose();
    }
  }
}

double AlignmentCost(const TrackingImage& image, const PinholeCamera& cam,
                     const std::vector<Eigen::Vector3d>& points_ref, const SE3& T_cur_ref,
                     const ceres::LossFunction* loss) {
  const Eigen::Matrix3d R = T_cur_ref.rotation();
  const Eigen::Vector3d& t = T_cur_ref.translation();
  double cost = 0.0;
  for (const auto& p_ref : points_ref) {
    double r;
    PointResidual(image, cam, R * p_ref + t, &r, nullptr);
    const double s = r * r;
    if (loss == nullptr) {
      cost += 0.5 * s;
    } else {
      double rho[3];
      loss->Evaluate(s, rho);
      cost += 0.5 * rho[0];
    }
  }
  return cost;
}

}  // namespace evtrack
