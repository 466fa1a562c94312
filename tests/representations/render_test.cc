#include "representations/render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "core/time.h"
#include "tests/representations/test_util.h"

namespace evtrack {
namespace {

// A tiny in-memory sequence: a vertical line of events at x = 10 every 1 ms,
// moving one pixel right every 10 ms, over 0.2 s, starting at t0.
class LineSequence : public Sequence {
 public:
  explicit LineSequence(int64_t t0) : t0_(t0), rig_(test::SmallRig(40, 30)) {
    for (int k = 0; k < 200; ++k)
      for (int y = 5; y < 25; ++y)
        events_.Append(static_cast<uint16_t>(5 + k / 10), static_cast<uint16_t>(y), t0_ + k * kNsPerMs,
                       k % 2);
  }
  std::string name() const override { return "line"; }
  std::string format() const override { return "memory"; }
  std::string path() const override { return "<memory>"; }
  const StereoRig& rig() const override { return rig_; }
  int64_t t_begin_ns() const override { return t0_; }
  int64_t t_end_ns() const override { return t0_ + 200 * kNsPerMs; }
  Status OpenEvents(CameraSide, std::unique_ptr<EventSource>* out) const override {
    out->reset(new Source(&events_));
    return Status::Ok();
  }

 private:
  class Source : public EventSource {
   public:
    explicit Source(const EventStream* s) : s_(s) {}
    Status ReadUntil(int64_t t_end_ns, EventStream* out) override {
      const size_t end = s_->LowerBound(t_end_ns);
      if (end > next_) out->Append(s_->SliceIndex(next_, end));
      next_ = std::max(next_, end);
      return Status::Ok();
    }
    bool Done() const override { return next_ >= s_->size(); }

   private:
    const EventStream* s_;
    size_t next_ = 0;
  };
  int64_t t0_;
  StereoRig rig_;
  EventStream events_;
};

std::string TempDir(const std::string& name) {
  const std::string d = std::string(EVTRACK_BINARY_DIR) + "/test_tmp/render_" + name;
  std::filesystem::remove_all(d);
  return d;
}

TEST(Render, FormatRenderTime) {
  EXPECT_EQ(FormatRenderTime(0.5), "0.5");
  EXPECT_EQ(FormatRenderTime(1.0), "1");
  EXPECT_EQ(FormatRenderTime(0.015), "0.015");
  EXPECT_EQ(FormatRenderTime(0.0), "0");
}

TEST(Render, WritesTimeSurfaceAndNegativeAtTheRequestedTime) {
  const LineSequence seq(1000 * kNsPerSec);
  RenderRequest req;
  req.rep = "ts";
  req.t_s = 0.1045;  // events up to k = 104, line at x = 15 since k = 100
  req.out_dir = TempDir("ts");
  YamlReader opts = YamlReader::FromString("blur_kernel: 1\n");
  req.rep_options = &opts;
  RenderResult res;
  const Status s = RenderAt(seq, req, &res);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(res.positive_png, req.out_dir + "/ts_0.1045.png");
  EXPECT_EQ(res.negative_png, req.out_dir + "/ts_0.1045_negative.png");
  EXPECT_EQ(res.events_read, 105u * 20u);
  EXPECT_EQ(res.t_ns, 1000 * kNsPerSec + 104500 * kNsPerUs);
  const cv::Mat pos = cv::imread(res.positive_png, cv::IMREAD_UNCHANGED);
  const cv::Mat neg = cv::imread(res.negative_png, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(pos.type(), CV_8U);
  ASSERT_EQ(pos.cols, 40);
  ASSERT_EQ(pos.rows, 30);
  // Column 15: latest event at k = 104 -> 0.5 ms old; column 14: k = 99 -> 5.5 ms old.
  EXPECT_EQ(pos.at<uint8_t>(10, 15), std::lround(255 * std::exp(-0.5 / 30.0)));
  EXPECT_EQ(pos.at<uint8_t>(10, 14), std::lround(255 * std::exp(-5.5 / 30.0)));
  EXPECT_EQ(pos.at<uint8_t>(10, 16), 0);
  EXPECT_EQ(pos.at<uint8_t>(2, 15), 0);
  EXPECT_EQ(neg.at<uint8_t>(10, 15), 255 - pos.at<uint8_t>(10, 15));
  EXPECT_EQ(neg.at<uint8_t>(2, 15), 255);
}

TEST(Render, EventMapWithNumEventsAndStamp) {
  const LineSequence seq(0);
  RenderRequest req;
  req.rep = "em";
  req.t_s = 0.0495;
  req.out_dir = TempDir("em");
  YamlReader opts = YamlReader::FromString("num_events: 40\nblur_kernel: 1\nstamp: window_middle\n");
  req.rep_options = &opts;
  RenderResult res;
  ASSERT_TRUE(RenderAt(seq, req, &res).ok());
  // Latest 40 events = k = 49 and 48 (20 each), both at x = 9.
  const cv::Mat pos = cv::imread(res.positive_png, cv::IMREAD_UNCHANGED);
  int set = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) set += pos.at<uint8_t>(y, x) == 255;
  EXPECT_EQ(set, 20);
  EXPECT_EQ(pos.at<uint8_t>(12, 9), 255);
  EXPECT_EQ(res.stamp_ns, 48500 * kNsPerUs);
  EXPECT_EQ(res.positive_png, req.out_dir + "/em_0.0495.png");
}

TEST(Render, RefusesBadRequests) {
  const LineSequence seq(0);
  RenderRequest req;
  req.out_dir = TempDir("bad");
  RenderResult res;
  req.t_s = 0.5;  // the sequence is 0.2 s long
  Status s = RenderAt(seq, req, &res);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("after the end"), std::string::npos) << s.message();
  req.t_s = -1;
  EXPECT_FALSE(RenderAt(seq, req, &res).ok());
  req.t_s = 0.1;
  req.rep = "nope";
  s = RenderAt(seq, req, &res);
  EXPECT_NE(s.message().find("unknown representation 'nope'"), std::string::npos) << s.message();
  req.rep = "ts";
  YamlReader opts = YamlReader::FromString("decay_s: -2\n", "ts.yaml");
  req.rep_options = &opts;
  s = RenderAt(seq, req, &res);
  EXPECT_NE(s.message().find("ts.yaml: key 'decay_s'"), std::string::npos) << s.message();
  req.rep_options = nullptr;
  req.out_dir = "/proc/evtrack_cannot_write_here";
  EXPECT_FALSE(RenderAt(seq, req, &res).ok());
}

}  // namespace
}  // namespace evtrack
