#include "core/projection.h"

#include <glog/logging.h>

#include <algorithm>

namespace evtrack {

namespace {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define EVTRACK_PROJECT_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#define EVTRACK_PROJECT_INLINE __attribute__((always_inline)) inline
#else
#define EVTRACK_PROJECT_CLONES
#define EVTRACK_PROJECT_INLINE inline
#endif

// Point i at p[3 i .. 3 i + 2]: a packed Vector3d array, which the compiler
// vectorises in place.
struct PackedPoints {
  const double* __restrict p;
  double a(size_t i) const { return p[3 * i]; }
  double b(size_t i) const { return p[3 * i + 1]; }
  double c(size_t i) const { return p[3 * i + 2]; }
};
// Structure of arrays.
struct SoaPoints {
  const double* __restrict x;
  const double* __restrict y;
  const double* __restrict z;
  double a(size_t i) const { return x[i]; }
  double b(size_t i) const { return y[i]; }
  double c(size_t i) const { return z[i]; }
};
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "packed Vector3d");

// The one loop. kCam / kUv: whether x, y, z / u, v are written (the other
// outputs always are).
template <bool kCam, bool kUv, class Points>
EVTRACK_PROJECT_INLINE void ProjectBody(Points in, size_t n, const double* __restrict Rm,
                                        const double* __restrict tv, double fx, double fy, double cx,
                                        double cy, int w, int h, double* __restrict xo, double* __restrict yo,
                                        double* __restrict zo, double* __restrict uo, double* __restrict vo,
                                        int32_t* __restrict pixel, uint8_t* __restrict inside) {
  const double wm1 = w - 1.0, hm1 = h - 1.0;
  for (size_t i = 0; i < n; ++i) {
    const double a = in.a(i), b = in.b(i), c = in.c(i);
    // Eigen's R * p (column-major R) + t, in its order of operations
    // (core/projection.h).
    const double x = Rm[0] * a + Rm[3] * b + Rm[6] * c + tv[0];
    const double y = Rm[1] * a + Rm[4] * b + Rm[7] * c + tv[1];
    const double z = Rm[2] * a + (Rm[5] * b + Rm[8] * c) + tv[2];
    const bool front = z >= kMinDepth;
    const double iz = 1.0 / (front ? z : 1.0);
    const double uu = fx * x * iz + cx, vv = fy * y * iz + cy;
    const bool ok = front && uu >= 0.0 && vv >= 0.0 && uu <= wm1 && vv <= hm1;
    const double us = ok ? uu : 0.0, vs = ok ? vv : 0.0;  // no conversion of NaN / huge values
    const int xi = static_cast<int>(us + 0.5), yi = static_cast<int>(vs + 0.5);
    if constexpr (kCam) {
      xo[i] = x;
      yo[i] = y;
      zo[i] = z;
    }
    if constexpr (kUv) {
      uo[i] = us;
      vo[i] = vs;
    }
    pixel[i] = yi * w + xi;
    inside[i] = ok ? 1 : 0;
  }
}

// The p_world of a MapPoint array: deinterleaved into structure-of-arrays
// blocks on the stack first (the 40-byte stride of MapPoint does not
// vectorise; a block stays in L1).
struct MapPoints {
  const MapPoint* p;
};

template <bool kCam, bool kUv>
EVTRACK_PROJECT_INLINE void Project(PackedPoints in, size_t n, const double* Rm, const double* tv, double fx,
                                    double fy, double cx, double cy, int w, int h, double* xo, double* yo,
                                    double* zo, double* uo, double* vo, int32_t* pixel, uint8_t* inside) {
  ProjectBody<kCam, kUv>(in, n, Rm, tv, fx, fy, cx, cy, w, h, xo, yo, zo, uo, vo, pixel, inside);
}

template <bool kCam, bool kUv>
EVTRACK_PROJECT_INLINE void Project(MapPoints in, size_t n, const double* Rm, const double* tv, double fx,
                                    double fy, double cx, double cy, int w, int h, double* xo, double* yo,
                                    double* zo, double* uo, double* vo, int32_t* pixel, uint8_t* inside) {
  constexpr size_t kBlock = 256;
  double a[kBlock], b[kBlock], c[kBlock];
  for (size_t s = 0; s < n; s += kBlock) {
    const size_t m = std::min(kBlock, n - s);
    for (size_t i = 0; i < m; ++i) {
      const Eigen::Vector3d& p = in.p[s + i].p_world;
      a[i] = p.x();
      b[i] = p.y();
      c[i] = p.z();
    }
    ProjectBody<kCam, kUv>(SoaPoints{a, b, c}, m, Rm, tv, fx, fy, cx, cy, w, h, kCam ? xo + s : xo,
                           kCam ? yo + s : yo, kCam ? zo + s : zo, kUv ? uo + s : uo, kUv ? vo + s : vo,
                           pixel + s, inside + s);
  }
}

#define EVTRACK_PROJECT_ARGS                                                                              \
  In in, size_t n, const double *Rm, const double *tv, double fx, double fy, double cx, double cy, int w, \
      int h, double *xo, double *yo, double *zo, double *uo, double *vo, int32_t *pixel, uint8_t *inside
#define EVTRACK_PROJECT_CALL(cam, uv) \
  Project<cam, uv>(in, n, Rm, tv, fx, fy, cx, cy, w, h, xo, yo, zo, uo, vo, pixel, inside)

// One clone set per input and output set.
template <class In>
EVTRACK_PROJECT_CLONES void ProjectAll(EVTRACK_PROJECT_ARGS) {
  EVTRACK_PROJECT_CALL(true, true);
}
template <class In>
EVTRACK_PROJECT_CLONES void ProjectCam(EVTRACK_PROJECT_ARGS) {
  EVTRACK_PROJECT_CALL(true, false);
}
template <class In>
EVTRACK_PROJECT_CLONES void ProjectUv(EVTRACK_PROJECT_ARGS) {
  EVTRACK_PROJECT_CALL(false, true);
}
template <class In>
EVTRACK_PROJECT_CLONES void ProjectPixel(EVTRACK_PROJECT_ARGS) {
  EVTRACK_PROJECT_CALL(false, false);
}
#undef EVTRACK_PROJECT_ARGS
#undef EVTRACK_PROJECT_CALL

template <class In>
void Dispatch(In in, size_t n, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const PinholeCamera& cam,
              int width, int height, const ProjectedPoints& out) {
  CHECK(out.pixel != nullptr && out.inside != nullptr);
  CHECK((out.x == nullptr) == (out.y == nullptr) && (out.x == nullptr) == (out.z == nullptr));
  CHECK((out.u == nullptr) == (out.v == nullptr));
  CHECK(width > 0 && height > 0);
  const bool cam_out = out.x != nullptr, uv = out.u != nullptr;
  auto* const f = cam_out && uv ? &ProjectAll<In>
                  : cam_out     ? &ProjectCam<In>
                  : uv          ? &ProjectUv<In>
                                : &ProjectPixel<In>;
  f(in, n, R.data(), t.data(), cam.fx, cam.fy, cam.cx, cam.cy, width, height, out.x, out.y, out.z, out.u,
    out.v, out.pixel, out.inside);
}

}  // namespace

void ProjectRectifiedBatch(const Eigen::Vector3d* points, size_t n, const Eigen::Matrix3d& R,
                           const Eigen::Vector3d& t, const PinholeCamera& cam, int width, int height,
                           const ProjectedPoints& out) {
  Dispatch(PackedPoints{n > 0 ? points->data() : nullptr}, n, R, t, cam, width, height, out);
}

void ProjectRectifiedBatch(const MapPoint* points, size_t n, const Eigen::Matrix3d& R,
                           const Eigen::Vector3d& t, const PinholeCamera& cam, int width, int height,
                           const ProjectedPoints& out) {
  Dispatch(MapPoints{points}, n, R, t, cam, width, height, out);
}

}  // namespace evtrack
