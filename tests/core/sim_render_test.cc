// Renderer and textures: exact depth, stereo disparity f*b/z, anti-aliasing.
#include <gtest/gtest.h>

#include <cmath>

#include "core/sim/motion.h"
#include "core/sim/renderer.h"
#include "core/sim/scene.h"

namespace evtrack {
namespace sim {
namespace {

PinholeCamera Cam(int w = 346, int h = 260, double f = 200) {
  PinholeCamera c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = f;
  c.cx = (w - 1) / 2.0 + 0.5;
  c.cy = h / 2.0;
  return c;
}

TEST(SimTexture, MipLevelsAverageAndSamplesHitTexels) {
  std::vector<float> img(64 * 32);
  for (int i = 0; i < 64 * 32; ++i) img[i] = static_cast<float>((i * 37) % 101) / 100.0f;
  const MipTexture t(64, 32, img);
  EXPECT_EQ(t.num_levels(), 7);  // 64x32 .. 1x1
  EXPECT_FLOAT_EQ(t.Sample(10.5f, 7.5f, 0), img[7 * 64 + 10]);
  EXPECT_FLOAT_EQ(t.Texel(1, 3, 2),
                  0.25f * (img[4 * 64 + 6] + img[4 * 64 + 7] + img[5 * 64 + 6] + img[5 * 64 + 7]));
  double mean = 0;
  for (float v : img) mean += v;
  mean /= img.size();
  EXPECT_NEAR(t.Texel(t.num_levels() - 1, 0, 0), mean, 1e-5);
  // Half-way between two texels: the average; lod blends levels linearly.
  EXPECT_FLOAT_EQ(t.Sample(11.0f, 7.5f, 0), 0.5f * (img[7 * 64 + 10] + img[7 * 64 + 11]));
  const float l1 = t.SampleLevel(20, 10, 1), l2 = t.SampleLevel(20, 10, 2);
  EXPECT_NEAR(t.Sample(20, 10, 1.25f), 0.75f * l1 + 0.25f * l2, 1e-6);
}

TEST(SimRender, DepthMatchesThePlaneGeometry) {
  const Scene scene = MakeScene(SceneKind::kOffice, 3);
  const PinholeCamera cam = Cam();
  const Renderer r(scene, cam);
  const SE3 T(RpyToRotation(Eigen::Vector3d(0.05, -0.1, 0.2)), Eigen::Vector3d(0.1, -0.2, 0.3));
  std::vector<float> depth(cam.width * cam.height), img(cam.width * cam.height);
  r.Render(T, img.data(), depth.data());
  const Eigen::Matrix3d R = T.rotation();
  double worst = 0;
  for (int y = 0; y < cam.height; y += 7)
    for (int x = 0; x < cam.width; x += 7) {
      const Eigen::Vector3d d((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1);
      const double z = (scene.wall_z - T.translation().z()) / (R * d).z();  // ray hits z = wall_z
      worst = std::max(worst, std::abs(depth[y * cam.width + x] - z) / z);
      EXPECT_NEAR(r.DepthAt(T, x, y), z, 1e-9 * z);
    }
  EXPECT_LT(worst, 1e-5);
  for (float v : img) ASSERT_TRUE(v >= 0 && v <= 1);
}

TEST(SimRender, StereoPairHasDisparityFbOverZ) {
  const Scene scene = MakeScene(SceneKind::kBoxes, 1);
  const PinholeCamera cam = Cam();
  const Renderer r(scene, cam);
  const double b = 0.15;
  const SE3 T_wl(RpyToRotation(Eigen::Vector3d(0.02, 0.03, -0.05)), Eigen::Vector3d(0.05, 0.02, 0.1));
  const SE3 T_wr = T_wl * SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(b, 0, 0));
  const int n = cam.width * cam.height;
  std::vector<float> il(n), ir(n), dl(n);
  r.Render(T_wl, il.data(), dl.data());
  r.Render(T_wr, ir.data(), nullptr);
  int checked = 0;
  double sum_abs = 0, min_z = 1e9, max_z = 0;
  for (int y = 20; y < cam.height - 20; y += 5)
    for (int x = 60; x < cam.width - 20; x += 5) {
      const double z = dl[y * cam.width + x];
      ASSERT_GT(z, 0);
      min_z = std::min(min_z, z);
      max_z = std::max(max_z, z);
      // The 3D point of the left pixel projects into the right camera at x - f b / z.
      const Eigen::Vector3d p_w =
          T_wl * (z * Eigen::Vector3d((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1));
      const Eigen::Vector3d p_r = T_wr.inverse() * p_w;
      const double xr = cam.fx * p_r.x() / p_r.z() + cam.cx, yr = cam.fy * p_r.y() / p_r.z() + cam.cy;
      EXPECT_NEAR(xr, x - cam.fx * b / z, 2e-4);
      EXPECT_NEAR(yr, y, 2e-4);
      // Unless occluded in the right view, the right camera sees the same point.
      const double zr = r.DepthAt(T_wr, xr, yr);
      if (std::abs(zr - z) > 1e-3) continue;
      const int x0 = static_cast<int>(std::floor(xr));
      const double a = xr - x0;
      const double vr = (1 - a) * ir[y * cam.width + x0] + a * ir[y * cam.width + x0 + 1];
      sum_abs += std::abs(vr - il[y * cam.width + x]);
      ++checked;
    }
  ASSERT_GT(checked, 1000);
  EXPECT_LT(sum_abs / checked, 0.03);  // same surface intensity (up to interpolation)
  EXPECT_LT(min_z, 2.0);               // boxes in front ...
  EXPECT_GT(max_z, 2.7);               // ... of the wall at 3 m
}

TEST(SimRender, SubPixelMotionChangesIntensitySmoothly) {
  const Scene scene = MakeScene(SceneKind::kCheckerboard, 2);
  const PinholeCamera cam = Cam(120, 90, 70);
  const Renderer r(scene, cam);
  const int n = cam.width * cam.height;
  std::vector<float> a(n), b(n);
  const double z = scene.wall_z, step_m = 0.05 * z / cam.fx;  // 0.05 px per step
  double worst = 0;
  r.Render(SE3(), a.data(), nullptr);
  for (int k = 1; k <= 20; ++k) {
    r.Render(SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(k * step_m, 0, 0)), b.data(), nullptr);
    for (int i = 0; i < n; ++i) worst = std::max(worst, double(std::abs(b[i] - a[i])));
    std::swap(a, b);
  }
  // Contrast 0.8 over an edge spread of >= 1 px: 0.05 px moves change a pixel
  // by at most ~0.04 (aliasing would jump by up to 0.8).
  EXPECT_LT(worst, 0.06);
  EXPECT_GT(worst, 0.005);  // but it does change
}

TEST(SimMotion, CatalogueMotionsHaveTheirSpeedsAndKeepTheWallInView) {
  const PinholeCamera cam = Cam();
  for (MotionKind kind : {MotionKind::kPlanar, MotionKind::kSixDof, MotionKind::kHover}) {
    for (SceneKind sk : {SceneKind::kOffice, SceneKind::kBoxes}) {
      Scene scene;  // geometry only (no texture needed for Intersect)
      if (sk == SceneKind::kOffice) {
        Quad q;
        q.origin = Eigen::Vector3d(-6, -5, 2.0);
        q.size_u = 12;
        q.size_v = 10;
        scene.quads.push_back(q);
        scene.wall_z = 2.0;
      } else {
        Quad q;
        q.origin = Eigen::Vector3d(-7, -6, 3.0);
        q.size_u = 14;
        q.size_v = 12;
        scene.quads.push_back(q);
        scene.wall_z = 3.0;
      }
      const auto m = MakeMotion(kind, 77, scene.wall_z);
      double path = 0, max_rot = 0;
      Eigen::Vector3d prev = m->Position(0);
      const SE3 T0 = m->T_world_cam(0);
      for (double t = 0.01; t <= 10.0; t += 0.01) {
        const Eigen::Vector3d p = m->Position(t);
        path += (p - prev).norm();
        prev = p;
        const SE3 T = m->T_world_cam(t);
        max_rot = std::max(max_rot, RotationAngle(T0.rotation().transpose() * T.rotation()) * 180 / M_PI);
        for (double u : {0.0, cam.width - 1.0})
          for (double v : {0.0, cam.height - 1.0}) {
            const Eigen::Vector3d d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
            double s = 0;
            int qi = -1;
            ASSERT_TRUE(scene.Intersect(T.translation(), T.rotation() * d, &s, &qi))
                << MotionKindName(kind) << " t = " << t << ": corner ray misses the wall";
            ASSERT_GT(s, 0.8);
          }
      }
      const double speed = path / 10.0;
      if (kind == MotionKind::kPlanar) {
        EXPECT_NEAR(speed, 0.3, 0.1);
        EXPECT_LT(max_rot, 8);
      }
      if (kind == MotionKind::kSixDof) {
        EXPECT_NEAR(speed, 1.0, 0.25);
        EXPECT_GT(max_rot, 20);
      }
    }
  }
}

TEST(SimMotion, ShortHoverSequencesStillHoverLongEnough) {
  for (double d : {2.0, 2.9, 3.0, 4.0, 4.99, 5.0, 10.0}) {
    const HoverTiming h = HoverTimingForDuration(d);
    const double hover = h.hover_end_s - (h.hover_start_s + h.ramp_s);
    EXPECT_GE(h.hover_start_s, 0.4 - 1e-9) << d;               // moves first
    EXPECT_LE(h.hover_end_s + h.ramp_s + 0.4, d + 1e-9) << d;  // and moves again
    if (d >= 2.9) {
      EXPECT_GE(hover, 1.5 - 1e-9) << d;
    }
  }
}

TEST(SimMotion, HoverStopsExceptForASmallJitter) {
  HoverTiming h;
  EXPECT_GE(h.hover_end_s - (h.hover_start_s + h.ramp_s), 1.5);
  const auto m = MakeMotion(MotionKind::kHover, 5, 2.0, h);
  const SE3 ref = m->T_world_cam(h.hover_start_s + h.ramp_s);
  double max_dp = 0, max_dr = 0, moving = 0;
  for (double t = h.hover_start_s + h.ramp_s; t <= h.hover_end_s; t += 0.005) {
    const SE3 T = m->T_world_cam(t);
    max_dp = std::max(max_dp, (T.translation() - ref.translation()).norm());
    max_dr = std::max(max_dr, RotationAngle(ref.rotation().transpose() * T.rotation()) * 180 / M_PI);
  }
  for (double t = 0; t < h.hover_start_s; t += 0.005)
    moving += (m->Position(t + 0.005) - m->Position(t)).norm();
  EXPECT_GT(max_dp, 0.0005);  // a few mm of jitter, not stillness
  EXPECT_LT(max_dp, 0.012);
  EXPECT_GT(max_dr, 0.03);  // a few tenths of a degree
  EXPECT_LT(max_dr, 0.6);
  EXPECT_GT(moving / h.hover_start_s, 0.25);  // it really moves before
}

}  // namespace
}  // namespace sim
}  // namespace evtrack
