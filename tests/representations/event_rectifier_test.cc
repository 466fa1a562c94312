#include "representations/event_rectifier.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/time.h"
#include "representations/event_map.h"
#include "representations/time_surface.h"
#include "tests/representations/test_util.h"

namespace evtrack {
namespace {

TEST(EventRectifier, KnownRawPixelLandsWhereTheRigSays) {
  const StereoRig rig = test::DistortedRig();
  ASSERT_FALSE(rig.events_rectified);
  for (const CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
    const EventRectifier rect(rig, side);
    int checked = 0;
    for (int y = 3; y < 260; y += 23)
      for (int x = 5; x < 346; x += 31) {
        const Eigen::Vector2d r = rig.RectifyPixel(side, Eigen::Vector2d(x, y));
        const int32_t idx = rect.Index(x, y);
        const bool inside =
            r.x() >= 0 && r.y() >= 0 && r.x() <= rig.rectified.width - 1 && r.y() <= rig.rectified.height - 1;
        if (!inside) {
          EXPECT_EQ(idx, -1);
          continue;
        }
        ASSERT_GE(idx, 0);
        EXPECT_EQ(idx % rect.width(), static_cast<int>(std::lround(r.x()))) << x << "," << y;
        EXPECT_EQ(idx / rect.width(), static_cast<int>(std::lround(r.y()))) << x << "," << y;
        ++checked;
      }
    EXPECT_GE(checked, 80);
    EXPECT_EQ(rect.Index(346, 0), -1);
    EXPECT_EQ(rect.Index(0, 260), -1);
  }
}

TEST(EventRectifier, DistortionMovesTheEventAndTheTsFollows) {
  const StereoRig rig = test::DistortedRig();
  // A raw pixel near the corner, where distortion and rectification move it
  // by several pixels; the TS must light the rectified pixel, not the raw one.
  const Eigen::Vector2d raw(40, 30);
  const Eigen::Vector2d r = rig.RectifyPixel(CameraSide::kLeft, raw);
  const int rx = static_cast<int>(std::lround(r.x())), ry = static_cast<int>(std::lround(r.y()));
  ASSERT_GT(std::hypot(rx - 40, ry - 30), 2.0) << "the test rig should move this pixel";
  TimeSurfaceOptions o;
  o.blur_kernel = 1;
  TimeSurface ts(rig, CameraSide::kLeft, o);
  EventStream s;
  s.Append(40, 30, 0, 1);
  ts.AddEvents(s.All());
  const std::vector<float> I = ts.BuildPositive(0);
  EXPECT_EQ(I[ry * ts.width() + rx], 255.f);
  EXPECT_EQ(I[30 * ts.width() + 40], 0.f);
  // Same for the EM.
  EventMapOptions eo;
  eo.blur_kernel = 1;
  EventMap em(rig, CameraSide::kLeft, eo);
  em.AddEvents(s.All());
  EXPECT_EQ(em.BuildPositive(0)[ry * em.width() + rx], 255.f);
}

TEST(EventRectifier, MaskMatchesTheRigAndMarksTrackingImage) {
  const StereoRig rig = test::DistortedRig();
  const EventRectifier rect(rig, CameraSide::kLeft);
  EXPECT_EQ(rect.valid_mask(), rig.RectifiedValidMask());
  // Every mask entry agrees with an explicit unrectify-and-test for both sides.
  for (const CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
    const std::vector<uint8_t> mask = RectifiedValidMask(rig, side);
    for (int y = 0; y < rig.rectified.height; y += 7)
      for (int x = 0; x < rig.rectified.width; x += 7) {
        const Eigen::Vector2d p = rig.UnrectifyPixel(side, Eigen::Vector2d(x, y));
        ASSERT_EQ(mask[y * rig.rectified.width + x], rig.raw(side).InImage(p.x(), p.y()) ? 1 : 0);
      }
  }
  TimeSurface ts(rig, CameraSide::kLeft);
  const auto img = ts.Build(0);
  EXPECT_EQ(img->valid(), rig.RectifiedValidMask());
}

TEST(EventRectifier, PreRectifiedRigIsIdentity) {
  const StereoRig rig = test::SmallRig(12, 9);
  const EventRectifier rect(rig, CameraSide::kRight);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 12; ++x) ASSERT_EQ(rect.Index(x, y), y * 12 + x);
  for (uint8_t m : rect.valid_mask()) ASSERT_EQ(m, 1);
}

}  // namespace
}  // namespace evtrack
