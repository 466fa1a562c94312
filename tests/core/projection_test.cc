// ProjectRectifiedBatch (the structure-of-arrays projection of the lean
// linearisation and the point selection) against the scalar rule it
// vectorises, point by point and bit for bit: p_cam = R * p + t as Eigen
// evaluates it, ProjectRectified's pixel and depth test, the bounds and
// nearest pixel of TrackingImage::IsValid; on points inside, outside, exactly
// on and one ulp beyond each border, behind and at the camera, at kMinDepth,
// and non-finite.
#include "core/projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core/geometry.h"

namespace evtrack {
namespace {

// Equal bits, or both NaN (a NaN's payload is not part of the contract).
bool SameDouble(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

struct Batch {
  std::vector<double> x, y, z, u, v;
  std::vector<int32_t> pixel;
  std::vector<uint8_t> inside;
  explicit Batch(size_t n) : x(n), y(n), z(n), u(n), v(n), pixel(n, -7), inside(n, 7) {}
  ProjectedPoints All() {
    ProjectedPoints o;
    o.x = x.data(), o.y = y.data(), o.z = z.data(), o.u = u.data(), o.v = v.data();
    o.pixel = pixel.data(), o.inside = inside.data();
    return o;
  }
  ProjectedPoints PixelOnly() {
    ProjectedPoints o;
    o.pixel = pixel.data(), o.inside = inside.data();
    return o;
  }
};

// Checks every output of ProjectRectifiedBatch(points, R, t) against the
// scalar code; *inside = the number of points inside.
void ExpectEqualsScalar(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& R,
                        const Eigen::Vector3d& t, const PinholeCamera& cam, int w, int h, int* inside) {
  const size_t n = points.size();
  Batch b(n);
  ProjectRectifiedBatch(points.data(), n, R, t, cam, w, h, b.All());
  // The map overload and the pixel-only output set: the same answer.
  std::vector<MapPoint> map(n);
  for (size_t i = 0; i < n; ++i) map[i] = {points[i], 0.5, 0.25};
  Batch m(n);
  ProjectRectifiedBatch(map.data(), n, R, t, cam, w, h, m.PixelOnly());
  *inside = 0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = R * points[i] + t;
    double u = 0.0, v = 0.0;
    const bool in = ProjectRectified(cam, p, &u, &v) && u >= 0.0 && v >= 0.0 && u <= w - 1.0 && v <= h - 1.0;
    *inside += in;
    ASSERT_TRUE(SameDouble(b.x[i], p.x()) && SameDouble(b.y[i], p.y()) && SameDouble(b.z[i], p.z()))
        << i << ": " << points[i].transpose();
    ASSERT_EQ(b.inside[i], in ? 1 : 0) << i << ": " << points[i].transpose() << " -> " << u << " " << v;
    ASSERT_TRUE(std::isfinite(b.u[i]) && std::isfinite(b.v[i])) << i;
    if (in) {
      ASSERT_TRUE(SameDouble(b.u[i], u) && SameDouble(b.v[i], v)) << i;
      ASSERT_EQ(b.pixel[i], static_cast<int>(v + 0.5) * w + static_cast<int>(u + 0.5)) << i;
    } else {
      ASSERT_EQ(b.u[i], 0.0) << i;
      ASSERT_EQ(b.v[i], 0.0) << i;
      ASSERT_EQ(b.pixel[i], 0) << i;
    }
    ASSERT_EQ(m.inside[i], b.inside[i]) << i;
    ASSERT_EQ(m.pixel[i], b.pixel[i]) << i;
  }
}

TEST(ProjectRectifiedBatch, EqualsTheScalarProjectionOnTheBordersBehindAndNonFinite) {
  // Powers of two: u = 256 x / z + 128 and v = 256 y / z + 64 are exact, so
  // a point lands exactly on a border (and nextafter just beyond it).
  PinholeCamera cam;
  cam.width = 257, cam.height = 129, cam.fx = cam.fy = 256.0, cam.cx = 128.0, cam.cy = 64.0;
  const int w = cam.width, h = cam.height;
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector3d> pts;
  const double e = std::ldexp(1.0, -20);  // pixels: exact at these magnitudes
  for (const double z : {1.0, 2.0, 0.5}) {
    // x, y of the pixel (u, v) at depth z, exactly.
    auto at = [&](double u, double v) {
      return Eigen::Vector3d((u - 128.0) / 256.0 * z, (v - 64.0) / 256.0 * z, z);
    };
    for (const double d : {0.0, e, -e}) {  // on, inside, outside (2^-20 px)
      pts.push_back(at(0.0 + d, 30.0));
      pts.push_back(at(w - 1.0 - d, 30.0));
      pts.push_back(at(100.0, 0.0 + d));
      pts.push_back(at(100.0, h - 1.0 - d));
    }
    pts.push_back(at(0.0, 0.0));  // the corners
    pts.push_back(at(w - 1.0, h - 1.0));
    pts.push_back(at(3.5, 7.5));  // half pixels: round up
  }
  // Depth test: behind, at the centre of projection, just below kMinDepth,
  // at it and above.
  for (const double z :
       {-1.0, -kMinDepth, 0.0, -0.0, std::nextafter(kMinDepth, 0.0), kMinDepth, 2 * kMinDepth})
    pts.emplace_back(0.0, 0.0, z);
  pts.emplace_back(1e-9, -1e-9, kMinDepth);
  pts.emplace_back(1.0, 1.0, -2.0);   // behind, its pixel would be inside
  pts.emplace_back(1e300, 0.0, 1.0);  // huge pixel
  pts.emplace_back(nan, 0.0, 1.0);
  pts.emplace_back(0.0, nan, 1.0);
  pts.emplace_back(0.0, 0.0, nan);
  pts.emplace_back(inf, 0.0, 1.0);
  pts.emplace_back(0.0, -inf, 1.0);
  pts.emplace_back(0.0, 0.0, inf);  // R * p: 0 * inf = NaN in x and y
  int in_identity = 0;
  ExpectEqualsScalar(pts, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), cam, w, h, &in_identity);
  // Per depth 8 on or just inside a border, 2 corners, 1 half pixel; then
  // kMinDepth, 2 kMinDepth and (1e-9, -1e-9, kMinDepth).
  EXPECT_EQ(in_identity, 3 * 11 + 3);
  // One ulp across each border (which side the scalar code puts them on).
  std::vector<Eigen::Vector3d> ulp;
  for (const Eigen::Vector3d& p : pts) {
    for (int k = 0; k < 3; ++k) {
      for (const double dir : {-inf, inf}) {
        Eigen::Vector3d q = p;
        q[k] = std::nextafter(q[k], dir);
        ulp.push_back(q);
      }
    }
  }
  int in_ulp = 0;
  ExpectEqualsScalar(ulp, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), cam, w, h, &in_ulp);
  EXPECT_GT(in_ulp, 0);
  EXPECT_LT(in_ulp, static_cast<int>(ulp.size()));

  // Posed, random points in and around the image (and a tail that is not a
  // multiple of any vector width), plus the special ones.
  const SE3 T(ExpSO3(Eigen::Vector3d(0.3, -0.2, 0.1)), Eigen::Vector3d(0.2, -0.4, 0.3));
  const SE3 T_inv = T.inverse();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uu(-0.1, 1.1), zz(-1.0, 4.0);
  std::vector<Eigen::Vector3d> posed = pts;
  for (int i = 0; i < 20011; ++i) {
    const double u = uu(rng) * (w - 1), v = uu(rng) * (h - 1), z = zz(rng);
    posed.push_back(T_inv * Eigen::Vector3d((u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z));
  }
  for (const std::vector<Eigen::Vector3d>* set : {&pts, &ulp})
    for (const Eigen::Vector3d& p : *set) posed.push_back(T_inv * p);  // near the borders, posed
  int in_posed = 0;
  ExpectEqualsScalar(posed, T.rotation(), T.translation(), cam, w, h, &in_posed);
  EXPECT_GT(in_posed, 10000);
  EXPECT_LT(in_posed, 17000);
}

TEST(ProjectRectifiedBatch, EmptyInputWritesNothing) {
  PinholeCamera cam;
  cam.width = 10, cam.height = 10, cam.fx = cam.fy = 5.0, cam.cx = cam.cy = 5.0;
  ProjectedPoints o;
  int32_t pixel = -3;
  uint8_t inside = 9;
  o.pixel = &pixel, o.inside = &inside;
  ProjectRectifiedBatch(static_cast<const Eigen::Vector3d*>(nullptr), 0, Eigen::Matrix3d::Identity(),
                        Eigen::Vector3d::Zero(), cam, 10, 10, o);
  EXPECT_EQ(pixel, -3);
  EXPECT_EQ(inside, 9);
}

}  // namespace
}  // namespace evtrack
