#include "representations/event_map.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/time.h"
#include "tests/representations/test_util.h"

namespace evtrack {
namespace {

using test::SmallRig;

EventMapOptions Em(int n) {
  EventMapOptions o;
  o.num_events = n;
  o.blur_kernel = 1;
  return o;
}

// Event i at pixel (i % 40, i / 40 % 30), time i ms: distinct pixels for i < 1200.
EventStream Ramp(int count, int first = 0) {
  EventStream s;
  for (int i = first; i < first + count; ++i)
    s.Append(static_cast<uint16_t>(i % 40), static_cast<uint16_t>(i / 40 % 30), int64_t{i} * kNsPerMs, i % 2);
  return s;
}

TEST(EventMap, ExactlyTheLatestNEventsAreSet) {
  const StereoRig rig = SmallRig();
  EventMap em(rig, CameraSide::kLeft, Em(100));
  const EventStream s = Ramp(500);
  // Fed in uneven chunks, as a streaming source would.
  em.AddEvents(s.SliceIndex(0, 17));
  em.AddEvents(s.SliceIndex(17, 333));
  em.AddEvents(s.SliceIndex(333, 500));
  EXPECT_EQ(em.events_added(), 500u);
  EXPECT_EQ(em.buffered(), 100u);
  const std::vector<float> I = em.BuildPositive(499 * kNsPerMs);
  for (int i = 0; i < 500; ++i) {
    const float expected = i >= 400 ? 255.f : 0.f;
    ASSERT_EQ(I[i], expected) << "event " << i;
  }
  for (size_t i = 500; i < I.size(); ++i) ASSERT_EQ(I[i], 0.f);
}

TEST(EventMap, EventsAfterTheQueryTimeAreExcluded) {
  const StereoRig rig = SmallRig();
  EventMap em(rig, CameraSide::kLeft, Em(100));
  const EventStream s = Ramp(500);
  em.AddEvents(s.All());
  // At t = 450 ms the buffer holds events 400..499; only 400..450 are <= t.
  const std::vector<float> I = em.BuildPositive(450 * kNsPerMs);
  for (int i = 0; i < 500; ++i) ASSERT_EQ(I[i], (i >= 400 && i <= 450) ? 255.f : 0.f) << i;
}

TEST(EventMap, NLargerThanTheStreamUsesAll) {
  const StereoRig rig = SmallRig();
  EventMap em(rig, CameraSide::kLeft, Em(4000));
  const EventStream s = Ramp(250);
  em.AddEvents(s.All());
  EXPECT_EQ(em.buffered(), 250u);
  const std::vector<float> I = em.BuildPositive(kNsPerSec);
  int set = 0;
  for (float v : I) {
    ASSERT_TRUE(v == 0.f || v == 255.f);
    set += v == 255.f;
  }
  EXPECT_EQ(set, 250);
}

TEST(EventMap, StampIsFrameTimeOrWindowMiddle) {
  const StereoRig rig = SmallRig();
  const EventStream s = Ramp(300);
  EventMap frame(rig, CameraSide::kLeft, Em(100));
  EventMapOptions o = Em(100);
  o.stamp = "window_middle";
  EventMap middle(rig, CameraSide::kLeft, o);
  frame.AddEvents(s.All());
  middle.AddEvents(s.All());
  const int64_t t = 310 * kNsPerMs;
  EXPECT_EQ(frame.Build(t)->t_ns(), t);
  // Window: events 200..299 ms -> middle 249.5 ms.
  EXPECT_EQ(middle.Build(t)->t_ns(), 249500 * kNsPerUs);
}

// em.quantize_8bit: the original blurs its 8-bit (CV_8UC1) event map, so
// the blurred image is stored rounded. One event through the 5x5 binomial
// blur: centre 255 * 36/256 = 35.86 -> 36, next-but-one 255 * 6/256 = 5.98 -> 6.
TEST(EventMap, Quantize8BitRoundsTheBlurredImageLikeTheOriginal) {
  const StereoRig rig = SmallRig();
  EventMapOptions o;  // 5x5 binomial blur
  o.num_events = 10;
  EventMap plain(rig, CameraSide::kLeft, o);
  o.quantize_8bit = true;
  EventMap q(rig, CameraSide::kLeft, o);
  EventStream s;
  s.Append(Event{20, 15, 0, 1});
  plain.AddEvents(s.All());
  q.AddEvents(s.All());
  const auto a = plain.Build(0), b = q.Build(0);
  for (float v : b->values()) ASSERT_EQ(v, std::nearbyint(v));
  EXPECT_NEAR(a->at(20, 15), 255.0 - 255.0 * 36.0 / 256.0, 1e-3);
  EXPECT_EQ(b->at(20, 15), 255.f - 36.f);
  EXPECT_EQ(b->at(22, 15), 255.f - 6.f);
  EXPECT_EQ(b->at(22, 17), 255.f - 1.f);  // 255 / 256 = 0.996 -> 1
  EXPECT_NE(a->at(20, 15), b->at(20, 15));
  EXPECT_EQ(a->at(0, 0), b->at(0, 0));  // blank stays 255
}

TEST(EventMap, NewWindowReadyAfterNNewEvents) {
  const StereoRig rig = SmallRig();
  EventMap em(rig, CameraSide::kLeft, Em(50));
  const EventStream s = Ramp(120);
  em.AddEvents(s.SliceIndex(0, 49));
  EXPECT_FALSE(em.NewWindowReady());
  em.AddEvents(s.SliceIndex(49, 50));
  EXPECT_TRUE(em.NewWindowReady());
  em.Build(50 * kNsPerMs);
  EXPECT_FALSE(em.NewWindowReady());
  EXPECT_EQ(em.events_since_build(), 0u);
  em.AddEvents(s.SliceIndex(50, 120));
  EXPECT_TRUE(em.NewWindowReady());
}

TEST(EventMap, TrackingImageIsNegativeOfBinaryImage) {
  const StereoRig rig = SmallRig();
  EventMap em(rig, CameraSide::kLeft, Em(10));
  const EventStream s = Ramp(10);
  em.AddEvents(s.All());
  const auto img = em.Build(kNsPerSec);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(img->values()[i], 0.f);
  EXPECT_EQ(img->values()[10], 255.f);
  // Blurred (5x5 binomial): an isolated event at (20, 15).
  EventMapOptions o;
  o.num_events = 1;
  EventMap blurred(rig, CameraSide::kLeft, o);
  const EventStream one = test::Stream({{20, 15, 0, 1}});
  blurred.AddEvents(one.All());
  const auto b = blurred.Build(0);
  EXPECT_NEAR(b->at(20, 15), 255.0 * (1.0 - 36.0 / 256.0), 1e-3);
  EXPECT_NEAR(b->at(21, 16), 255.0 * (1.0 - 16.0 / 256.0), 1e-3);
}

TEST(EventMap, PolarityOptionFiltersBeforeCounting) {
  const StereoRig rig = SmallRig();
  EventMapOptions o = Em(10);
  o.polarity = "on";
  EventMap em(rig, CameraSide::kLeft, o);
  const EventStream s = Ramp(100);  // odd i are ON
  em.AddEvents(s.All());
  const std::vector<float> I = em.BuildPositive(kNsPerSec);
  // The latest 10 ON events: 81, 83, ..., 99.
  for (int i = 0; i < 100; ++i) ASSERT_EQ(I[i], (i >= 81 && i % 2 == 1) ? 255.f : 0.f) << i;
}

TEST(EventMapOptions, CheckRejectsBadValues) {
  std::string why;
  EventMapOptions o;
  EXPECT_EQ(o.num_events, 4000);
  EXPECT_TRUE(o.Check(&why));
  o.num_events = 0;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("num_events"), std::string::npos) << why;
  o = EventMapOptions();
  o.stamp = "start";
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("stamp"), std::string::npos) << why;
  o = EventMapOptions();
  o.trigger = "sometimes";
  EXPECT_FALSE(o.Check(&why));
}

}  // namespace
}  // namespace evtrack
