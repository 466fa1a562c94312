// The autodiff twin of the analytic alignment cost (tests, benchmarks). All
// Jet instantiations live in this one translation unit to keep builds fast.
#include <ceres/autodiff_cost_function.h>
#include <ceres/jet.h>
#include <glog/logging.h>

#include "costs/alignment_cost.h"
#include "costs/alignment_cost_internal.h"

namespace evtrack {
namespace internal {
namespace {

enum class RotationKind { kQuaternion, kEuler, kCayley };

inline double Scalar(double v) { return v; }
template <int N>
inline double Scalar(const ceres::Jet<double, N>& v) {
  return v.a;
}

// Row-major R(x) for the rotation parameters of each parameterisation; the
// same formulas as PoseParameterization::Rotation.
template <typename T>
void RotationOf(RotationKind kind, const T* x, T* R) {
  using std::cos;
  using std::sin;
  const T one(1.0), two(2.0);
  switch (kind) {
    case RotationKind::kQuaternion: {  // (x, y, z, w), I + 2w[v]x + 2[v]x^2
      const T &qx = x[0], &qy = x[1], &qz = x[2], &qw = x[3];
      R[0] = one - two * (qy * qy + qz * qz);
      R[1] = two * (qx * qy - qw * qz);
      R[2] = two * (qx * qz + qw * qy);
      R[3] = two * (qx * qy + qw * qz);
      R[4] = one - two * (qx * qx + qz * qz);
      R[5] = two * (qy * qz - qw * qx);
      R[6] = two * (qx * qz - qw * qy);
      R[7] = two * (qy * qz + qw * qx);
      R[8] = one - two * (qx * qx + qy * qy);
      return;
    }
    case RotationKind::kEuler: {  // Rz(yaw) Ry(pitch) Rx(roll)
      const T cr = cos(x[0]), sr = sin(x[0]), cp = cos(x[1]), sp = sin(x[1]), cy = cos(x[2]), sy = sin(x[2]);
      R[0] = cy * cp;
      R[1] = cy * sp * sr - sy * cr;
      R[2] = cy * sp * cr + sy * sr;
      R[3] = sy * cp;
      R[4] = sy * sp * sr + cy * cr;
      R[5] = sy * sp * cr - cy * sr;
      R[6] = -sp;
      R[7] = cp * sr;
      R[8] = cp * cr;
      return;
    }
    case RotationKind::kCayley: {  // ((1 - c'c) I + 2 [c]x + 2 c c') / (1 + c'c)
      const T &a = x[0], &b = x[1], &c = x[2];
      const T n2 = a * a + b * b + c * c;
      const T d = one / (one + n2);
      const T m = one - n2;
      R[0] = (m + two * a * a) * d;
      R[1] = (two * (a * b - c)) * d;
      R[2] = (two * (a * c + b)) * d;
      R[3] = (two * (a * b + c)) * d;
      R[4] = (m + two * b * b) * d;
      R[5] = (two * (b * c - a)) * d;
      R[6] = (two * (a * c - b)) * d;
      R[7] = (two * (b * c + a)) * d;
      R[8] = (m + two * c * c) * d;
      return;
    }
  }
  LOG(FATAL) << "unknown rotation kind";
}

struct AlignmentFunctor {
  const TrackingImage& image;
  const PinholeCamera& cam;
  const Eigen::Vector3d* points;
  int n;
  RotationKind kind;
  int rotation_size;

  template <typename T>
  bool operator()(const T* x, T* residuals) const {
    T R[9] = {};
    RotationOf(kind, x, R);
    const T* t = x + rotation_size;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& q = points[i];
      const T X = R[0] * q.x() + R[1] * q.y() + R[2] * q.z() + t[0];
      const T Y = R[3] * q.x() + R[4] * q.y() + R[5] * q.z() + t[1];
      const T Z = R[6] * q.x() + R[7] * q.y() + R[8] * q.z() + t[2];
      if (!(Scalar(Z) >= kMinDepth)) {
        residuals[i] = T(kBlankResidual);
        continue;
      }
      const T u = cam.fx * X / Z + cam.cx;
      const T v = cam.fy * Y / Z + cam.cy;
      if (!image.IsValid(Scalar(u), Scalar(v))) {
        residuals[i] = T(kBlankResidual);
        continue;
      }
      T val;
      image.Sample(u, v, &val);
      if (Scalar(val) > kBlankResidual) val = T(kBlankResidual);
      residuals[i] = val;
    }
    return true;
  }
};

RotationKind KindOf(const PoseParameterization& param) {
  const std::string name = param.name();
  if (name == "se3" || name == "so3xr3") return RotationKind::kQuaternion;
  if (name == "euler") return RotationKind::kEuler;
  CHECK_EQ(name, "cayley") << "no autodiff twin for parameterisation " << name;
  return RotationKind::kCayley;
}

}  // namespace

ceres::CostFunction* CreateAutodiffAlignmentCost(const TrackingImage& image, const PinholeCamera& cam,
                                                 const Eigen::Vector3d* points, int n,
                                                 const PoseParameterization& param) {
  auto* f = new AlignmentFunctor{image, cam, points, n, KindOf(param), param.rotation_size()};
  if (param.ambient_size() == 7)
    return new ceres::AutoDiffCostFunction<AlignmentFunctor, ceres::DYNAMIC, 7>(f, n);
  CHECK_EQ(param.ambient_size(), 6);
  return new ceres::AutoDiffCostFunction<AlignmentFunctor, ceres::DYNAMIC, 6>(f, n);
}

}  // namespace internal
}  // namespace evtrack
