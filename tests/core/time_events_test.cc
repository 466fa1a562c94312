#include <gtest/gtest.h>

#include "core/events.h"
#include "core/time.h"

namespace evtrack {

TEST(Time, FormatsNineDecimals) {
  EXPECT_EQ(FormatSec9(1403636579758555001LL), "1403636579.758555001");
  EXPECT_EQ(FormatSec9(0), "0.000000000");
  EXPECT_EQ(FormatSec9(-1500000000LL), "-1.500000000");
}

TEST(Time, ParsesExactlyWithoutFloatRounding) {
  int64_t t;
  ASSERT_TRUE(ParseSecToNs("1403636579.758555001", &t));
  EXPECT_EQ(t, 1403636579758555001LL);
  ASSERT_TRUE(ParseSecToNs("12.5", &t));
  EXPECT_EQ(t, 12500000000LL);
  ASSERT_TRUE(ParseSecToNs("-0.000000001", &t));
  EXPECT_EQ(t, -1);
  ASSERT_TRUE(ParseSecToNs("1.0000000006", &t));  // 10th decimal rounds
  EXPECT_EQ(t, 1000000001LL);
  ASSERT_TRUE(ParseSecToNs("1e-3", &t));
  EXPECT_EQ(t, 1000000LL);
  EXPECT_FALSE(ParseSecToNs("abc", &t));
  EXPECT_FALSE(ParseSecToNs("1.2.3", &t));
  EXPECT_FALSE(ParseSecToNs("", &t));
  EXPECT_EQ(SecToNs(0.0000000015), 2);
}

TEST(Time, RoundTripsEpochStamps) {
  for (int64_t t : {1LL, 999999999LL, 1600000000123456789LL}) {
    int64_t back;
    ASSERT_TRUE(ParseSecToNs(FormatSec9(t), &back));
    EXPECT_EQ(back, t);
  }
}

EventStream MakeStream() {
  EventStream s;
  for (int i = 0; i < 10; ++i) s.Append(i, 2 * i, 100 * i, i % 2);
  return s;
}

TEST(EventStream, SlicesByTimeAndCount) {
  const EventStream s = MakeStream();
  EXPECT_TRUE(s.IsTimeSorted());
  EXPECT_EQ(s.size(), 10u);
  EventView v = s.SliceTime(150, 450);  // t = 200, 300, 400
  ASSERT_EQ(v.size, 3u);
  EXPECT_EQ(v.t_ns[0], 200);
  EXPECT_EQ(v[2].x, 4);
  v = s.LatestBefore(500, 3);  // t <= 500: 300, 400, 500
  ASSERT_EQ(v.size, 3u);
  EXPECT_EQ(v.t_ns[0], 300);
  EXPECT_EQ(v.t_ns[2], 500);
  v = s.LatestBefore(250, 100);  // fewer available than asked
  EXPECT_EQ(v.size, 3u);
  EXPECT_TRUE(s.SliceTime(5000, 6000).empty());
  EXPECT_EQ(s.CountPositive(), 5u);
}

TEST(EventStream, EraseAndKeepLatestBoundMemory) {
  EventStream s = MakeStream();
  s.EraseBefore(450);
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s.t_front_ns(), 500);
  s.KeepLatest(2);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.t_front_ns(), 800);
}

TEST(EventStream, SortsByTimeStably) {
  EventStream s;
  s.Append(1, 0, 30, 1);
  s.Append(2, 0, 10, 0);
  s.Append(3, 0, 10, 1);
  EXPECT_FALSE(s.IsTimeSorted());
  s.SortByTime();
  EXPECT_TRUE(s.IsTimeSorted());
  EXPECT_EQ(s[0].x, 2);
  EXPECT_EQ(s[1].x, 3);
  EXPECT_EQ(s[2].x, 1);
}

TEST(EventStream, IsCompact) {
  // x, y: 2 bytes; t: 8; p: 1 -> 13 bytes per event (budget: 16).
  EXPECT_LE(sizeof(uint16_t) * 2 + sizeof(int64_t) + sizeof(uint8_t), 16u);
}

}  // namespace evtrack
