// Event Camera Dataset text folders: exact timestamps, calibration, ground
// truth, monocular, and damaged lines (errors name the file and the line).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>

#include "core/io/ecd.h"
#include "core/time.h"

namespace evtrack {
namespace {

std::string TempDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string d = ::testing::TempDir() + info->test_suite_name() + "_" + info->name() + "_" + name;
  ::mkdir(d.c_str(), 0755);
  return d;
}
void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const char kEvents[] =
    "1468939993.067416 10 20 1\n"
    "1468939993.067416123 239 179 0\n"
    "1468939993.0674162 0 0 1\n"
    "\n"
    "1468939993.5 5 6 0\n"
    "1468939994.000000001 7 8 1\n";

TEST(TextEcd, FolderRoundTripIsExact) {
  const std::string dir = TempDir("seq");
  Write(dir + "/events.txt", kEvents);
  Write(dir + "/calib.txt",
        "199.092366542 198.82882047 132.192071378 110.712660011 -0.368436311798 0.150947243557 "
        "-0.000296130534385 -0.000759431726241 0.0\n");
  Write(dir + "/groundtruth.txt",
        "1468939993.0 0.1 0.2 0.3 0 0 0 1\n1468939993.5 0.2 0.2 0.3 0 0 0.0998334 0.9950042\n");
  EXPECT_TRUE(IsEcdFolder(dir));
  std::unique_ptr<Sequence> seq;
  const Status s = OpenEcdSequence(dir, DatasetConfig(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->format(), "ecd");
  EXPECT_FALSE(seq->has_right());
  EXPECT_EQ(seq->t_begin_ns(), 1468939993067416000LL);
  EXPECT_EQ(seq->t_end_ns(), 1468939994000000001LL);
  const PinholeCamera& cam = seq->rig().left;
  EXPECT_EQ(cam.width, 240);
  EXPECT_EQ(cam.height, 180);
  EXPECT_DOUBLE_EQ(cam.fx, 199.092366542);
  EXPECT_EQ(cam.distortion, DistortionModel::kRadTan);
  ASSERT_EQ(cam.coeffs.size(), 5u);
  EXPECT_DOUBLE_EQ(cam.coeffs[3], -0.000759431726241);
  ASSERT_NE(seq->groundtruth(), nullptr);
  EXPECT_EQ(seq->groundtruth()->size(), 2u);
  EXPECT_EQ((*seq->groundtruth())[1].t_ns, 1468939993500000000LL);

  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
  EventStream a, b;
  ASSERT_TRUE(src->ReadUntil(1468939993067416123LL, &a).ok());  // exclusive end
  ASSERT_EQ(a.size(), 1u);
  EXPECT_FALSE(src->Done());
  ASSERT_TRUE(src->ReadUntil(INT64_MAX, &b).ok());
  EXPECT_TRUE(src->Done());
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(a[0].t_ns, 1468939993067416000LL);
  EXPECT_EQ(a[0].x, 10);
  EXPECT_EQ(a[0].y, 20);
  EXPECT_EQ(a[0].polarity, 1);
  EXPECT_EQ(b[0].t_ns, 1468939993067416123LL);
  EXPECT_EQ(b[0].x, 239);
  EXPECT_EQ(b[0].y, 179);
  EXPECT_EQ(b[0].polarity, 0);
  EXPECT_EQ(b[1].t_ns, 1468939993067416200LL);
  EXPECT_EQ(b[3].t_ns, 1468939994000000001LL);

  const Status r = seq->OpenEvents(CameraSide::kRight, &src);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("monocular"), std::string::npos);
}

Status ReadAll(const std::string& dir) {
  std::unique_ptr<Sequence> seq;
  EVTRACK_RETURN_IF_ERROR(OpenEcdSequence(dir, DatasetConfig(), &seq));
  std::unique_ptr<EventSource> src;
  EVTRACK_RETURN_IF_ERROR(seq->OpenEvents(CameraSide::kLeft, &src));
  EventStream ev;
  while (!src->Done()) EVTRACK_RETURN_IF_ERROR(src->ReadUntil(INT64_MAX, &ev));
  return Status::Ok();
}

TEST(TextEcd, DamagedLinesNameFileAndLine) {
  const std::string dir = TempDir("bad");
  const std::string ev = dir + "/events.txt";
  std::remove((dir + "/calib.txt").c_str());  // left over from an earlier run
  struct Case {
    std::string text, want;
  };
  const std::vector<Case> cases = {
      {"1.0 1 2 1\n1.1 1 2 0\n1.2 3 4\n1.3 1 1 1\n", ":3: expected 4 fields 't x y p', got 3"},
      {"1.0 1 2 1\n1.1 1 2 2\n1.3 1 1 1\n", ":2: polarity must be 0 or 1, got '2'"},
      {"1.0 1 2 1\n1.1 240 2 0\n1.3 1 1 1\n", ":2: event at (x 240, y 2) is outside the 240 x 180 sensor"},
      {"1.0 1 2 1\n0.9 1 2 0\n1.3 1 1 1\n",
       ":2: timestamp 0.900000000 is before the previous event's 1.000000000"},
      {"1.0 1 2 1\n1.2.3 1 2 0\n1.3 1 1 1\n", ":2: bad timestamp '1.2.3'"},
      {"1.0 1 2 1\n1.1 -1 2 0\n1.3 1 1 1\n", ":2: x and y must be non-negative integers"},
      {"1.0 1 2 1 9\n", ":1: expected 4 fields 't x y p', got 5"},
  };
  for (const Case& c : cases) {
    Write(ev, c.text);
    const Status s = ReadAll(dir);
    ASSERT_FALSE(s.ok()) << c.want;
    EXPECT_NE(s.message().find(ev + c.want), std::string::npos) << s.message();
  }
  Write(ev, "1.0 1 2 1\n");
  Write(dir + "/calib.txt", "199 198 132 110 -0.36 0.15 0 0\n");
  const Status s = ReadAll(dir);
  EXPECT_NE(s.message().find(dir + "/calib.txt:1: expected 9 numbers"), std::string::npos) << s.message();
}

TEST(TextEcd, FastSecondsParserAgreesWithTheCoreParser) {
  for (const std::string t : {"0", "1", "1468939993.067416", "1468939993.067416123", "1468939993.0674161235",
                              "1468939993.0674161234", "0.000000001", ".5", "5.", "+2.25", "-3.000000007",
                              "1e-3", "1.5E2", "9000000000.999999999"}) {
    int64_t a = 0, b = 0;
    ASSERT_TRUE(ParseSecToNs(t, &a)) << t;
    ASSERT_TRUE(ParseSecToNsFast(t.data(), t.data() + t.size(), &b)) << t;
    EXPECT_EQ(a, b) << t;
  }
  for (const std::string t : {"", ".", "1..2", "1.2.3", "abc", "1 2", "--1"}) {
    int64_t v;
    EXPECT_FALSE(ParseSecToNsFast(t.data(), t.data() + t.size(), &v)) << t;
  }
}

}  // namespace
}  // namespace evtrack
