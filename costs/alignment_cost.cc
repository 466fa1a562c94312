#include "costs/alignment_cost.h"

#include <ceres/sized_cost_function.h>
#include <glog/logging.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <typeinfo>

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

// Row of dr/dxi in the canonical tangent (left perturbation): dp/dxi =
// [I, -[p]x]  =>  dr/dxi = [w^T, (p x w)^T].
inline void CanonicalRow(const Eigen::Vector3d& p, const Eigen::Vector3d& w, double* row) {
  row[0] = w.x();
  row[1] = w.y();
  row[2] = w.z();
  row[3] = p.y() * w.z() - p.z() * w.y();
  row[4] = p.z() * w.x() - p.x() * w.z();
  row[5] = p.x() * w.y() - p.y() * w.x();
}

// Upper triangle of a 6x6 symmetric matrix, 21 entries row-major.
inline Matrix6d FromUpper(const double* h) {
  Matrix6d H;
  int k = 0;
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c) H(r, c) = H(c, r) = h[k++];
  return H;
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
      double row[6];
      CanonicalRow(p, w, row);
      for (int k = 0; k < 6; ++k) (*J_canonical)(i, k) = row[k];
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

Matrix6d TangentFromCanonical(const PoseParameterization& param, const double* x) {
  const int A = param.ambient_size();
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> C(A, 6), P(A, 6);
  param.CanonicalJacobian(x, C.data());
  CHECK(param.manifold()->PlusJacobian(x, P.data()));
  return C.completeOrthogonalDecomposition().solve(Eigen::MatrixXd(P));
}

namespace {

// The hot loops of LinearizeAlignment, in structure of arrays, each a plain
// loop the compiler vectorises (the reductions through `omp simd`,
// -fopenmp-simd, no OpenMP runtime). Built for the x86-64 baseline, x86-64-v3
// (AVX2) and x86-64-v4 (AVX-512), picked at run time; -ffp-contract=off keeps
// the clones' bits the same (costs/CMakeLists.txt).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define EVTRACK_LIN_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#define EVTRACK_LIN_INLINE __attribute__((always_inline)) inline
#else
#define EVTRACK_LIN_CLONES
#define EVTRACK_LIN_INLINE inline
#endif

struct LinearizeScratch {
  std::vector<double> px, py, pz, u, v, fu, fv, val, gu, gv, j[6], wh, wg, rho0, rho1, rho2, r;
  std::vector<uint8_t> inb, ok, interior;
  std::vector<int32_t> base, mask_idx;
  void Resize(size_t n) {
    for (std::vector<double>* a :
         {&px, &py, &pz, &u, &v, &fu, &fv, &val, &gu, &gv, &wh, &wg, &rho0, &rho1, &rho2, &r})
      a->resize(n);
    for (auto& a : j) a.resize(n);
    for (std::vector<uint8_t>* a : {&inb, &ok, &interior}) a->resize(n);
    base.resize(n);
    mask_idx.resize(n);
  }
};

// The bicubic cell of every point from its pixel (u, v) and inb
// (core/projection.h's ProjectRectifiedBatch: u = v = 0 if not inb): base
// index of the 4x4 taps and fractions; interior = inb and
// TrackingImage::IsInterior (the others are sampled by Sample afterwards;
// their cell is a dummy in-range one).
EVTRACK_LIN_CLONES
void BicubicCells(int n, int w, int h, const double* __restrict u, const double* __restrict v,
                  const uint8_t* __restrict inb, int32_t* __restrict base, double* __restrict fu,
                  double* __restrict fv, uint8_t* __restrict interior) {
  for (int i = 0; i < n; ++i) {
    const double cu = std::floor(u[i]), cv = std::floor(v[i]);
    const int col = static_cast<int>(cu), row = static_cast<int>(cv);
    const bool inter = inb[i] != 0 && col >= 1 && row >= 1 && col + 2 < w && row + 2 < h;
    base[i] = inter ? (row - 1) * w + (col - 1) : 0;
    fu[i] = inter ? u[i] - cu : 0.0;
    fv[i] = inter ? v[i] - cv : 0.0;
    interior[i] = inter ? 1 : 0;
  }
}

// ok = inb and the mask at the nearest pixel (a byte gather, branch-free);
// returns the number of ok points, *border = those not interior.
int MaskTest(int n, const uint8_t* __restrict mask, const int32_t* __restrict mask_idx,
             const uint8_t* __restrict inb, const uint8_t* __restrict interior, uint8_t* __restrict ok,
             int* border) {
  int valid = 0, on_border = 0;
  for (int i = 0; i < n; ++i) {
    const uint8_t k = inb[i] & (mask[mask_idx[i]] != 0 ? 1 : 0);
    ok[i] = k;
    valid += k;
    on_border += k & (interior[i] ^ 1);
  }
  *border = on_border;
  return valid;
}

// TrackingImage::SampleCell for every point.
EVTRACK_LIN_CLONES
void SampleCells(const float* __restrict values, int stride, int n, const int32_t* __restrict base,
                 const double* __restrict fu, const double* __restrict fv, double* __restrict val,
                 double* __restrict gu, double* __restrict gv) {
  for (int i = 0; i < n; ++i) {
    double value, dx, dy;
    TrackingImage::SampleCell(values, base[i], stride, fu[i], fv[i], &value, &dx, &dy);
    val[i] = value;
    gu[i] = dx;
    gv[i] = dy;
  }
}

// The robust loss of the residuals, by kind: none, Ceres' HuberLoss
// (transcribed, bit for bit: HuberLoss::Evaluate in Ceres 2.1
// internal/ceres/loss_function.cc; tests/costs check it against the virtual
// call), or any other loss through its virtual Evaluate, called before the
// rows (rho arrays).
enum class LossKind { kNone, kHuber, kPrecomputed };

// Huber's a from a ceres::HuberLoss (a_ and b_ = a * a are private):
// rho'(s) = a / sqrt(s) above b, exact at s = 2^200 (sqrt = 2^100, a power of
// two, for any a < 2^100).
double HuberScale(const ceres::LossFunction& loss) {
  double rho[3];
  const double s = std::ldexp(1.0, 200);
  loss.Evaluate(s, rho);
  return rho[1] * std::ldexp(1.0, 100);
}

// Ceres' Corrector (internal::CorrectResidual's formula) or ESVO's scaling
// for rho = loss(s), s = r^2: wh = j_scale^2 (on H), wg = j_scale r_scale r
// (on g).
EVTRACK_LIN_INLINE void RobustWeight(double s, double r, double p1, double p2, bool esvo, double* wh,
                                     double* wg) {
  const double sqrt_rho1 = std::sqrt(p1);
  double r_scale = sqrt_rho1, j_scale = sqrt_rho1;
  if (esvo) {
    r_scale = std::sqrt(std::max(p1, 0.0));
    j_scale = 1.0;
  } else if (s != 0.0 && p2 > 0.0) {
    const double alpha = 1.0 - std::sqrt(1.0 + 2.0 * s * p2 / p1);
    r_scale = sqrt_rho1 / (1.0 - alpha);
    j_scale = sqrt_rho1 * (1.0 - alpha);
  }
  *wh = j_scale * j_scale;
  *wg = j_scale * (r_scale * r);
}

template <LossKind kKind>
EVTRACK_LIN_INLINE double RowsBody(int n, double fx, double fy, const double* __restrict px,
                                   const double* __restrict py, const double* __restrict pz,
                                   const uint8_t* __restrict ok, const double* __restrict val,
                                   const double* __restrict gu, const double* __restrict gv,
                                   const double* __restrict rho0, const double* __restrict rho1,
                                   const double* __restrict rho2, double huber_a, double huber_b, bool esvo,
                                   double inlier_residual, double* __restrict r_out, double* __restrict j0,
                                   double* __restrict j1, double* __restrict j2, double* __restrict j3,
                                   double* __restrict j4, double* __restrict j5, double* __restrict wh,
                                   double* __restrict wg, int* inliers_out) {
  double cost = 0.0, inliers = 0.0;  // one reduction type: GCC vectorises the loop
#pragma omp simd reduction(+ : cost, inliers)
  for (int i = 0; i < n; ++i) {
    const bool over = val[i] > kBlankResidual;
    const bool good = ok[i] != 0;
    const double r = good && !over ? val[i] : kBlankResidual;
    const double g_u = good && !over ? gu[i] : 0.0, g_v = good && !over ? gv[i] : 0.0;
    const double x = good ? px[i] : 0.0, y = good ? py[i] : 0.0, z = good ? pz[i] : 1.0;  // NaN-free rows
    const double iz = 1.0 / z;
    const double a = g_u * fx * iz, b = g_v * fy * iz;
    const double w0 = a, w1 = b, w2 = -(a * x + b * y) * iz;
    r_out[i] = r;
    j0[i] = w0;
    j1[i] = w1;
    j2[i] = w2;
    j3[i] = y * w2 - z * w1;
    j4[i] = z * w0 - x * w2;
    j5[i] = x * w1 - y * w0;
    inliers += good && std::abs(r) <= inlier_residual ? 1.0 : 0.0;
    const double s = r * r;
    double p0 = s, p1 = 1.0, p2 = 0.0;
    if constexpr (kKind == LossKind::kHuber) {
      const double sr = std::sqrt(s);
      const bool outlier = s > huber_b;
      p0 = outlier ? 2.0 * huber_a * sr - huber_b : s;
      p1 = outlier ? std::max(std::numeric_limits<double>::min(), huber_a / sr) : 1.0;
      p2 = outlier ? -p1 / (2.0 * s) : 0.0;
    } else if constexpr (kKind == LossKind::kPrecomputed) {
      p0 = rho0[i];
      p1 = rho1[i];
      p2 = rho2[i];
    }
    if constexpr (kKind == LossKind::kNone) {
      wh[i] = 1.0;
      wg[i] = r;
      cost += 0.5 * s;
    } else if constexpr (kKind == LossKind::kHuber) {
      // Huber's rho'' <= 0: the corrector is sqrt(rho') on residual and row
      // (RobustWeight's first case, without the other one's square roots).
      const double sqrt_rho1 = std::sqrt(p1);
      const double r_scale = sqrt_rho1, j_scale = esvo ? 1.0 : sqrt_rho1;
      wh[i] = j_scale * j_scale;
      wg[i] = j_scale * (r_scale * r);
      cost += 0.5 * p0;
    } else {
      RobustWeight(s, r, p1, p2, esvo, &wh[i], &wg[i]);
      cost += 0.5 * p0;
    }
  }
  *inliers_out = static_cast<int>(inliers);
  return cost;
}

#define EVTRACK_ROWS_ARGS                                                                                    \
  int n, double fx, double fy, const double *__restrict px, const double *__restrict py,                     \
      const double *__restrict pz, const uint8_t *__restrict ok, const double *__restrict val,               \
      const double *__restrict gu, const double *__restrict gv, const double *__restrict rho0,               \
      const double *__restrict rho1, const double *__restrict rho2, double huber_a, double huber_b,          \
      bool esvo, double inlier_residual, double *__restrict r, double *__restrict j0, double *__restrict j1, \
      double *__restrict j2, double *__restrict j3, double *__restrict j4, double *__restrict j5,            \
      double *__restrict wh, double *__restrict wg, int *inliers
#define EVTRACK_ROWS_CALL(kind)                                                                           \
  return RowsBody<kind>(n, fx, fy, px, py, pz, ok, val, gu, gv, rho0, rho1, rho2, huber_a, huber_b, esvo, \
                        inlier_residual, r, j0, j1, j2, j3, j4, j5, wh, wg, inliers);

// Residual of every point (clamped to 255; 255 and zero gradient if not
// ok), its canonical Jacobian row [w, p x w] (w = PullBackImageGradient's
// formula), the weights of the normal equations from rho = loss(r^2)
// (Ceres' Corrector, internal::CorrectResidual's formula, or ESVO's
// scaling: wh = j_scale^2 on H, wg = j_scale r_scale r on g) and the inlier
// count (ok and |r| <= inlier_residual); returns the cost sum 0.5 rho. One
// clone set per loss kind.
EVTRACK_LIN_CLONES double RowsPlain(EVTRACK_ROWS_ARGS){EVTRACK_ROWS_CALL(LossKind::kNone)} EVTRACK_LIN_CLONES
    double RowsHuber(EVTRACK_ROWS_ARGS){EVTRACK_ROWS_CALL(LossKind::kHuber)} EVTRACK_LIN_CLONES
    double RowsPrecomputed(EVTRACK_ROWS_ARGS) {
  EVTRACK_ROWS_CALL(LossKind::kPrecomputed)
}
#undef EVTRACK_ROWS_ARGS
#undef EVTRACK_ROWS_CALL

// h (upper triangle, 21, row-major) += sum_i wh_i J_i J_i^T and g += sum_i
// wg_i J_i over [b, e); wh = null: weights 1, no g.
EVTRACK_LIN_CLONES
void AccumulateNormal(const double* __restrict j0, const double* __restrict j1, const double* __restrict j2,
                      const double* __restrict j3, const double* __restrict j4, const double* __restrict j5,
                      const double* __restrict wh, const double* __restrict wg, int b, int e, double* h,
                      double* g) {
  double h00 = 0, h01 = 0, h02 = 0, h03 = 0, h04 = 0, h05 = 0, h11 = 0, h12 = 0, h13 = 0, h14 = 0, h15 = 0;
  double h22 = 0, h23 = 0, h24 = 0, h25 = 0, h33 = 0, h34 = 0, h35 = 0, h44 = 0, h45 = 0, h55 = 0;
  double g0 = 0, g1 = 0, g2 = 0, g3 = 0, g4 = 0, g5 = 0;
  if (wh == nullptr) {
#pragma omp simd reduction(+ : h00, h01, h02, h03, h04, h05, h11, h12, h13, h14, h15, h22, h23, h24, h25, h33, \
                           h34, h35, h44, h45, h55)
    for (int i = b; i < e; ++i) {
      const double a0 = j0[i], a1 = j1[i], a2 = j2[i], a3 = j3[i], a4 = j4[i], a5 = j5[i];
      h00 += a0 * a0, h01 += a0 * a1, h02 += a0 * a2, h03 += a0 * a3, h04 += a0 * a4, h05 += a0 * a5;
      h11 += a1 * a1, h12 += a1 * a2, h13 += a1 * a3, h14 += a1 * a4, h15 += a1 * a5;
      h22 += a2 * a2, h23 += a2 * a3, h24 += a2 * a4, h25 += a2 * a5;
      h33 += a3 * a3, h34 += a3 * a4, h35 += a3 * a5;
      h44 += a4 * a4, h45 += a4 * a5;
      h55 += a5 * a5;
    }
  } else {
#pragma omp simd reduction(+ : h00, h01, h02, h03, h04, h05, h11, h12, h13, h14, h15, h22, h23, h24, h25, h33, \
                           h34, h35, h44, h45, h55, g0, g1, g2, g3, g4, g5)
    for (int i = b; i < e; ++i) {
      const double s = wh[i], t = wg[i];
      const double a0 = j0[i], a1 = j1[i], a2 = j2[i], a3 = j3[i], a4 = j4[i], a5 = j5[i];
      const double b0 = s * a0, b1 = s * a1, b2 = s * a2, b3 = s * a3, b4 = s * a4, b5 = s * a5;
      h00 += b0 * a0, h01 += b0 * a1, h02 += b0 * a2, h03 += b0 * a3, h04 += b0 * a4, h05 += b0 * a5;
      h11 += b1 * a1, h12 += b1 * a2, h13 += b1 * a3, h14 += b1 * a4, h15 += b1 * a5;
      h22 += b2 * a2, h23 += b2 * a3, h24 += b2 * a4, h25 += b2 * a5;
      h33 += b3 * a3, h34 += b3 * a4, h35 += b3 * a5;
      h44 += b4 * a4, h45 += b4 * a5;
      h55 += b5 * a5;
      g0 += t * a0, g1 += t * a1, g2 += t * a2, g3 += t * a3, g4 += t * a4, g5 += t * a5;
    }
  }
  const double hs[21] = {h00, h01, h02, h03, h04, h05, h11, h12, h13, h14, h15,
                         h22, h23, h24, h25, h33, h34, h35, h44, h45, h55};
  for (int k = 0; k < 21; ++k) h[k] += hs[k];
  if (g != nullptr) {
    const double gs[6] = {g0, g1, g2, g3, g4, g5};
    for (int k = 0; k < 6; ++k) g[k] += gs[k];
  }
}

}  // namespace

void LinearizeAlignment(const TrackingImage& image, const PinholeCamera& cam,
                        const Eigen::Vector3d* points_ref, int n, const PoseParameterization& param,
                        const ceres::LossFunction* loss, const double* x, const LinearizeOptions& options,
                        AlignmentNormalEquations* out) {
  thread_local LinearizeScratch sc;
  sc.Resize(static_cast<size_t>(std::max(n, 1)));
  const SE3 T = param.ToPose(x);
  const Eigen::Matrix3d R = T.rotation();
  const Eigen::Vector3d t = T.translation();
  const bool normal = options.normal;
  const int bs = normal ? options.canonical_batch_size : 0;
  const int w = image.width();
  // p_cam, pixel, nearest pixel and bounds (core/projection.h), then the
  // bicubic cells.
  ProjectedPoints proj;
  proj.x = sc.px.data();
  proj.y = sc.py.data();
  proj.z = sc.pz.data();
  proj.u = sc.u.data();
  proj.v = sc.v.data();
  proj.pixel = sc.mask_idx.data();
  proj.inside = sc.inb.data();
  ProjectRectifiedBatch(points_ref, static_cast<size_t>(n), R, t, cam, w, image.height(), proj);
  BicubicCells(n, w, image.height(), sc.u.data(), sc.v.data(), sc.inb.data(), sc.base.data(), sc.fu.data(),
               sc.fv.data(), sc.interior.data());
  int border = 0;
  const int valid = MaskTest(n, image.valid().data(), sc.mask_idx.data(), sc.inb.data(), sc.interior.data(),
                             sc.ok.data(), &border);
  SampleCells(image.values().data(), w, n, sc.base.data(), sc.fu.data(), sc.fv.data(), sc.val.data(),
              sc.gu.data(), sc.gv.data());
  if (border > 0) {
    for (int i = 0; i < n; ++i) {  // the 4x4 neighbourhood crosses the border: Ceres' clamped interpolator
      if (sc.ok[i] && !sc.interior[i]) image.Sample(sc.u[i], sc.v[i], &sc.val[i], &sc.gu[i], &sc.gv[i]);
    }
  }
  double* const j[6] = {sc.j[0].data(), sc.j[1].data(), sc.j[2].data(),
                        sc.j[3].data(), sc.j[4].data(), sc.j[5].data()};
  // The loss by kind: Ceres' HuberLoss itself (not a subclass) inline,
  // any other through its virtual Evaluate first.
  const double inlier_residual =
      options.inlier_residual >= 0.0 ? options.inlier_residual : -std::numeric_limits<double>::infinity();
  double huber_a = 0.0, huber_b = 0.0;
  LossKind kind = LossKind::kNone;
  if (loss != nullptr && typeid(*loss) == typeid(ceres::HuberLoss)) {
    kind = LossKind::kHuber;
    huber_a = HuberScale(*loss);
    huber_b = huber_a * huber_a;
  } else if (loss != nullptr) {
    kind = LossKind::kPrecomputed;
    for (int i = 0; i < n; ++i) {  // the residual as RowAndWeights forms it
      const bool over = sc.val[i] > kBlankResidual;
      const double r = sc.ok[i] && !over ? sc.val[i] : kBlankResidual;
      double rho[3];
      loss->Evaluate(r * r, rho);
      sc.rho0[i] = rho[0];
      sc.rho1[i] = rho[1];
      sc.rho2[i] = rho[2];
    }
  }
  int inliers = 0;
  auto* const rows = kind == LossKind::kNone    ? &RowsPlain
                     : kind == LossKind::kHuber ? &RowsHuber
                                                : &RowsPrecomputed;
  const double cost = rows(
      n, cam.fx, cam.fy, sc.px.data(), sc.py.data(), sc.pz.data(), sc.ok.data(), sc.val.data(), sc.gu.data(),
      sc.gv.data(), sc.rho0.data(), sc.rho1.data(), sc.rho2.data(), huber_a, huber_b, options.esvo_weighting,
      inlier_residual, sc.r.data(), j[0], j[1], j[2], j[3], j[4], j[5], sc.wh.data(), sc.wg.data(), &inliers);
  out->points_inlier = options.inlier_residual >= 0.0 ? inliers : -1;
  out->cost = cost;
  out->points_valid = valid;
  out->H_canonical_batches.clear();
  if (!normal) {
    out->JtJ.setZero();
    out->Jtr.setZero();
    return;
  }
  double h[21] = {0}, g[6] = {0};
  AccumulateNormal(j[0], j[1], j[2], j[3], j[4], j[5], sc.wh.data(), sc.wg.data(), 0, n, h, g);
  if (bs > 0) {
    out->H_canonical_batches.reserve((n + bs - 1) / bs);
    for (int b = 0; b < n; b += bs) {
      double hb[21] = {0};
      AccumulateNormal(j[0], j[1], j[2], j[3], j[4], j[5], nullptr, nullptr, b, std::min(n, b + bs), hb,
                       nullptr);
      out->H_canonical_batches.push_back(FromUpper(hb));
    }
  }
  const Matrix6d M = TangentFromCanonical(param, x);
  out->JtJ = M.transpose() * FromUpper(h) * M;
  out->Jtr = M.transpose() * Eigen::Map<const Vector6d>(g);
}

void LinearizeAlignment(const TrackingImage& image, const PinholeCamera& cam,
                        const std::vector<Eigen::Vector3d>& points_ref, const PoseParameterization& param,
                        const ceres::LossFunction* loss, const double* x, bool normal,
                        int canonical_batch_size, AlignmentNormalEquations* out) {
  LinearizeOptions o;
  o.normal = normal;
  o.canonical_batch_size = canonical_batch_size;
  LinearizeAlignment(image, cam, points_ref.data(), static_cast<int>(points_ref.size()), param, loss, x, o,
                     out);
}

}  // namespace evtrack
