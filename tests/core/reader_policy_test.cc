// The ordering and range policy of every event reader (core/io/sequence.h):
// backwards stamps, duplicates, events outside the sensor, non-finite and
// out-of-range stamps; and reading work that follows the input's size, not
// its time span (counted in ReadUntil calls, not timed).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>

#include <cmath>
#include <fstream>

#include "core/io/aedat4.h"
#include "core/io/dataset_config.h"
#include "core/io/ecd.h"
#include "core/io/event_h5_datasets.h"
#include "core/io/h5_depth.h"
#include "core/io/h5_events.h"
#include "core/io/mvsec.h"
#include "core/io/ros_msgs.h"
#include "core/io/rosbag.h"
#include "core/io/rosbag_sequence.h"
#include "core/io/rosbag_writer.h"
#include "core/time.h"

namespace evtrack {
namespace {

using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + info->test_suite_name() + "_" + info->name() + "_" + name;
}
void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Counts the calls that reach the wrapped source.
class CountingSource : public EventSource {
 public:
  explicit CountingSource(EventSource* inner) : inner_(inner) {}
  Status ReadUntil(int64_t t, EventStream* out) override {
    ++reads;
    return inner_->ReadUntil(t, out);
  }
  bool Done() const override { return inner_->Done(); }
  Status PeekNextTime(bool* has, int64_t* t) override { return inner_->PeekNextTime(has, t); }
  int reads = 0;

 private:
  EventSource* inner_;
};

// Reads everything like `evtrack info` (0.5 s chunks); returns the status.
Status DrainCounting(EventSource* src, int64_t t0, EventStream* all, int* reads) {
  CountingSource c(src);
  const Status s = ForEachEventChunk(&c, t0, kNsPerSec / 2, [&](const EventStream& chunk) {
    all->Append(chunk.All());
    return Status::Ok();
  });
  *reads = c.reads;
  return s;
}

std::unique_ptr<Sequence> OpenEcd(const std::string& dir, const std::string& events, Status* st) {
  ::mkdir(dir.c_str(), 0755);
  Write(dir + "/events.txt", events);
  std::unique_ptr<Sequence> seq;
  *st = OpenEcdSequence(dir, DatasetConfig(), &seq);
  return seq;
}

TEST(ReaderPolicyEcd, OneStampFarOutOfOrderFailsFastNamingTheLine) {
  // The case: `00192385000` typed for `0.192385000` (6 years ahead).
  const std::string dir = TempPath("seq");
  Status st;
  auto seq = OpenEcd(dir,
                     "0.100000000 1 2 1\n0.150000000 3 4 0\n00192385000 5 6 1\n0.192386000 7 8 0\n"
                     "0.300000000 9 10 1\n",
                     &st);
  ASSERT_TRUE(st.ok()) << st.message();
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
  EventStream all;
  int reads = 0;
  st = DrainCounting(src.get(), seq->t_begin_ns(), &all, &reads);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr(dir + "/events.txt:4: timestamp 0.192386000 is before the previous "
                                            "event's 192385000.000000000"));
  EXPECT_LE(reads, 4);  // not one per half second of the 6-year span
}

TEST(ReaderPolicyEcd, StrayLastStampCostsOneStepAndDuplicatesAreKept) {
  const std::string dir = TempPath("seq");
  Status st;
  auto seq = OpenEcd(dir, "0.1 1 2 1\n0.1 1 2 1\n0.1 1 2 1\n0.2 3 4 0\n192385000.0 5 6 1\n", &st);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(seq->t_end_ns(), 192385000 * kNsPerSec);  // the span is what the file says
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
  EventStream all;
  int reads = 0;
  ASSERT_TRUE(DrainCounting(src.get(), seq->t_begin_ns(), &all, &reads).ok());
  ASSERT_EQ(all.size(), 5u);
  for (int i = 0; i < 3; ++i) {  // repeated identical events: delivered unchanged
    EXPECT_EQ(all[i].t_ns, 100 * kNsPerMs);
    EXPECT_EQ(all[i].x, 1);
  }
  EXPECT_EQ(all[4].t_ns, 192385000 * kNsPerSec);
  EXPECT_LE(reads, 4);
}

TEST(ReaderPolicyEcd, OutsideTheSensorAndOverflowingStampsAreErrors) {
  Status st;
  auto seq = OpenEcd(TempPath("a"), "0.1 1 2 1\n0.2 240 3 0\n0.3 1 1 1\n", &st);  // 240 x 180 sensor
  ASSERT_TRUE(st.ok()) << st.message();
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
  EventStream all;
  int reads;
  st = DrainCounting(src.get(), seq->t_begin_ns(), &all, &reads);
  EXPECT_THAT(st.message(), HasSubstr("events.txt:2: event at (x 240, y 3) is outside the 240 x 180 sensor"));
  // 1e300 s does not fit int64 ns: a bad timestamp, never undefined behaviour.
  OpenEcd(TempPath("b"), "0.1 1 2 1\n1e300 1 2 0\n", &st);
  EXPECT_THAT(st.message(), HasSubstr("bad timestamp '1e300'"));
  OpenEcd(TempPath("c"), "99999999999 1 2 1\n", &st);
  EXPECT_THAT(st.message(), HasSubstr("bad timestamp '99999999999'"));
  int64_t t;
  EXPECT_FALSE(ParseSecToNs("-1e20", &t));
  EXPECT_TRUE(ParseSecToNs("9e9", &t));
}

// ---- DSEC-layout HDF5

void WriteRawDsec(const std::string& path, const std::vector<uint16_t>& x, const std::vector<uint16_t>& y,
                  const std::vector<int64_t>& t_us, int64_t t_offset, bool chunked_unwritten = false) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hsize_t n[1] = {x.size()};
  auto put = [&](const char* name, hid_t mt, hid_t ft, const void* data) {
    hid_t space = H5Screate_simple(1, n, nullptr);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (chunked_unwritten) {
      const hsize_t chunk[1] = {2};
      H5Pset_chunk(dcpl, 1, chunk);
    }
    hid_t ds = H5Dcreate2(f, name, ft, space, lcpl, dcpl, H5P_DEFAULT);
    if (!chunked_unwritten) H5Dwrite(ds, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
  };
  std::vector<uint8_t> p(x.size(), 1);
  put("events/x", H5T_NATIVE_UINT16, H5T_STD_U16LE, x.data());
  put("events/y", H5T_NATIVE_UINT16, H5T_STD_U16LE, y.data());
  put("events/t", H5T_NATIVE_INT64, H5T_STD_I64LE, t_us.data());
  put("events/p", H5T_NATIVE_UINT8, H5T_STD_U8LE, p.data());
  hid_t scalar = H5Screate(H5S_SCALAR);
  hid_t o = H5Dcreate2(f, "t_offset", H5T_STD_I64LE, scalar, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(o, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &t_offset);
  H5Dclose(o);
  H5Sclose(scalar);
  H5Pclose(lcpl);
  H5Fclose(f);
}

TEST(ReaderPolicyH5, BackwardsAcrossChunksIsAnErrorNamingTheElement) {
  const std::string p = TempPath("ev.h5");
  // Sorted inside each 0.5 s chunk, backwards between them (element 3).
  WriteRawDsec(p, {1, 2, 3, 4, 5}, {1, 1, 1, 1, 1}, {0, 100, 600000, 50, 700000}, 0);
  std::unique_ptr<H5EventReader> r;
  ASSERT_TRUE(H5EventReader::Open(p, &r).ok());
  EventStream all;
  int reads;
  const Status st = DrainCounting(r.get(), 0, &all, &reads);
  EXPECT_THAT(st.message(), HasSubstr(p + ": dataset 'events/t' is not time-sorted at element 3"));
}

TEST(ReaderPolicyH5, HugeGapCostsOneStepAndEqualStampsAreKept) {
  const std::string p = TempPath("ev.h5");
  WriteRawDsec(p, {1, 1, 2, 3}, {1, 1, 1, 1}, {0, 0, 10, 4000000000LL}, 0);  // 4000 s gap
  std::unique_ptr<H5EventReader> r;
  ASSERT_TRUE(H5EventReader::Open(p, &r).ok());
  EventStream all;
  int reads;
  ASSERT_TRUE(DrainCounting(r.get(), 0, &all, &reads).ok());
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].t_ns, all[1].t_ns);
  EXPECT_EQ(all[3].t_ns, 4000000000LL * 1000);
  EXPECT_LE(reads, 4);
}

TEST(ReaderPolicyH5, OverflowingStampsUnstoredDataAndOutsideTheSensorAreErrors) {
  std::unique_ptr<H5EventReader> r;
  const std::string a = TempPath("a.h5");
  WriteRawDsec(a, {1}, {1}, {0}, INT64_MAX / 2);  // t_offset * 1000 would overflow
  EXPECT_THAT(H5EventReader::Open(a, &r).message(), HasSubstr(a + ": dataset 't_offset' = "));
  const std::string b = TempPath("b.h5");
  WriteRawDsec(b, {1, 1}, {1, 1}, {0, INT64_MAX / 4}, 0);
  EXPECT_THAT(H5EventReader::Open(b, &r).message(), HasSubstr(b + ": dataset 'events/t', element 1: "));
  const std::string c = TempPath("c.h5");
  WriteRawDsec(c, {1, 2, 3}, {1, 1, 1}, {0, 1, 2}, 0, /*chunked_unwritten=*/true);
  EXPECT_THAT(H5EventReader::Open(c, &r).message(),
              HasSubstr(c + ": dataset 'events/x' has no data stored in the file"));
  const std::string d = TempPath("d.h5");
  WriteRawDsec(d, {1, 640, 3}, {1, 1, 1}, {0, 1, 2}, 0);
  ASSERT_TRUE(H5EventReader::Open(d, &r).ok());
  std::unique_ptr<EventSource> src = CheckPixels(std::move(r), 640, 480);
  EventStream all;
  int reads;
  EXPECT_THAT(DrainCounting(src.get(), 0, &all, &reads).message(),
              HasSubstr(d + ": events/x,y index 1: (x 640, y 1) is outside the 640 x 480 sensor"));
}

TEST(ReaderPolicyH5, DepthNonFiniteReadsAsNoSurface) {
  const std::string p = TempPath("depth.h5");
  H5DepthWriter w;
  ASSERT_TRUE(w.Open(p, 3, 1).ok());
  const float d[3] = {NAN, -1.0f, 2.5f};
  ASSERT_TRUE(w.Append(5, d).ok());
  ASSERT_TRUE(w.Close().ok());
  std::unique_ptr<H5DepthReader> r;
  ASSERT_TRUE(H5DepthReader::Open(p, &r).ok());
  std::vector<float> out;
  ASSERT_TRUE(r->Read(0, &out).ok());
  EXPECT_EQ(out, (std::vector<float>{0.0f, 0.0f, 2.5f}));
}

// ---- MVSEC (float64 rows)

std::string WriteMvsecRows(const std::string& path, const std::vector<double>& rows) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hsize_t dims[2] = {rows.size() / 4, 4};
  hid_t space = H5Screate_simple(2, dims, nullptr);
  hid_t ds = H5Dcreate2(f, "davis/left/events", H5T_IEEE_F64LE, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data());
  H5Dclose(ds);
  H5Sclose(space);
  H5Pclose(lcpl);
  H5Fclose(f);
  return path;
}

Status DrainMvsec(const std::string& path, EventStream* all, int* reads) {
  std::unique_ptr<Sequence> seq;
  EVTRACK_RETURN_IF_ERROR(OpenMvsecSequence(path, DatasetConfig(), &seq));
  std::unique_ptr<EventSource> src;
  EVTRACK_RETURN_IF_ERROR(seq->OpenEvents(CameraSide::kLeft, &src));
  return DrainCounting(src.get(), seq->t_begin_ns(), all, reads);
}

TEST(ReaderPolicyMvsec, NonFiniteOutOfRangeAndBackwardsStampsAreErrorsNamingTheRow) {
  struct Case {
    double t2;
    const char* want;
  } cases[] = {{NAN, "row 1: non-finite timestamp"},
               {INFINITY, "row 1: non-finite timestamp"},
               {1e300, "row 1: timestamp "},
               {0.5, "row 1: timestamp 0.500000000 is before the previous event's 1.000000000"}};
  for (const Case& c : cases) {
    const std::string p =
        WriteMvsecRows(TempPath("x_data.hdf5"), {1, 2, 1.0, 1, 3, 4, c.t2, -1, 5, 6, 2.0, 1});
    EventStream all;
    int reads;
    const Status st = DrainMvsec(p, &all, &reads);
    EXPECT_THAT(st.message(), HasSubstr(p + ": dataset 'davis/left/events', " + c.want)) << c.t2;
  }
  const std::string p = WriteMvsecRows(TempPath("y_data.hdf5"), {1, 2, 1.0, 1, NAN, 4, 1.5, -1});
  EventStream all;
  int reads;
  EXPECT_THAT(DrainMvsec(p, &all, &reads).message(),
              HasSubstr("row 1: pixel (nan, 4.000000) is not an integer "
                        "pixel of the 346 x 260 sensor"));
}

TEST(ReaderPolicyMvsec, StrayStampFarAheadCostsOneStepDuplicatesKept) {
  const std::string p =
      WriteMvsecRows(TempPath("x_data.hdf5"), {1, 2, 1.0, 1, 1, 2, 1.0, 1, 3, 4, 1.1, -1, 5, 6, 2e8, 1});
  EventStream all;
  int reads;
  ASSERT_TRUE(DrainMvsec(p, &all, &reads).ok());
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].t_ns, all[1].t_ns);
  EXPECT_LE(reads, 4);
}

// ---- ROS bags: overlapping messages are merged (the one repair); an event
// older than one already delivered is an error.

TEST(ReaderPolicyBag, MessagesOlderThanDeliveredEventsAreAnError) {
  const std::string p = TempPath("x.bag");
  BagWriter w;
  ASSERT_TRUE(w.Open(p).ok());
  const uint32_t c = w.AddConnection("/davis/left/events", "dvs_msgs/EventArray");
  auto msg = [&](int64_t t0) {
    EventStream ev;
    for (int i = 0; i < 3; ++i) ev.Append(1, 1, t0 + i * 1000, 1);
    std::vector<uint8_t> bytes;
    EncodeEventArray(RosHeader{0, t0, ""}, 346, 260, ev.All(), &bytes);
    return bytes;
  };
  ASSERT_TRUE(w.Write(c, kNsPerSec, msg(kNsPerSec)).ok());
  ASSERT_TRUE(w.Write(c, 2 * kNsPerSec, msg(kNsPerSec + 500)).ok());  // overlaps: merged
  ASSERT_TRUE(w.Write(c, 3 * kNsPerSec, msg(3 * kNsPerSec)).ok());
  ASSERT_TRUE(w.Write(c, 4 * kNsPerSec, msg(kNsPerSec / 2)).ok());  // far back: error
  ASSERT_TRUE(w.Close().ok());
  std::unique_ptr<BagReader> bag;
  ASSERT_TRUE(BagReader::Open(p, &bag).ok());
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(OpenBagEventSource(*bag, "/davis/left/events", 346, 260, &src).ok());
  EventStream all;
  int reads;
  const Status st = DrainCounting(src.get(), 0, &all, &reads);
  EXPECT_THAT(st.message(), HasSubstr(p + ": event 6 (t 0.500000000 s) is older than an event already read"));
  ASSERT_GE(all.size(), 6u);
  EXPECT_TRUE(all.IsTimeSorted());  // the overlapping pair came out merged
  EXPECT_EQ(all[1].t_ns, kNsPerSec + 500);
}

// The readers that landed after the policy (AEDAT4, TUM-VIE, M3ED) follow it.
EventStream PolicyEvents(const std::vector<int64_t>& t_us, uint16_t x_last = 3) {
  EventStream ev;
  for (size_t i = 0; i < t_us.size(); ++i)
    ev.Append(i + 1 == t_us.size() ? x_last : 1, 2, t_us[i] * 1000, i % 2 == 0);
  return ev;
}

std::unique_ptr<EventSource> OpenLeft(const std::string& path, Status* st, int64_t* t0) {
  std::unique_ptr<Sequence> seq;
  *st = OpenSequence(path, SequenceOpenOptions(), &seq);
  if (!st->ok()) return nullptr;
  std::unique_ptr<EventSource> src;
  *st = seq->OpenEvents(CameraSide::kLeft, &src);
  *t0 = seq->t_begin_ns();
  return src;
}

TEST(ReaderPolicyAedat4, BackwardsIsAnErrorNamingThePacketStrayStampCostsOneStepDuplicatesKept) {
  const int64_t t0 = 1700000000000000LL;  // us
  std::vector<int64_t> t;
  for (int i = 0; i < 40; ++i) t.push_back(t0 + 1000 * (i / 2));  // pairs of equal stamps
  t.push_back(t0 + 3000LL * 86400 * 1000000);                     // one stamp 3000 days ahead
  const std::string a = TempPath("stray.aedat4");
  ASSERT_TRUE(WriteAedat4Events(a, 1, PolicyEvents(t), nullptr, 346, 260, 8).ok());
  Status st;
  int64_t begin;
  std::unique_ptr<EventSource> src = OpenLeft(a, &st, &begin);
  ASSERT_TRUE(st.ok()) << st.message();
  EventStream all;
  int reads;
  ASSERT_TRUE(DrainCounting(src.get(), begin, &all, &reads).ok());
  ASSERT_EQ(all.size(), t.size());
  EXPECT_EQ(all[0].t_ns, all[1].t_ns);
  EXPECT_LE(reads, 8);   // 3000 days in 0.5 s steps would be 518 million
  t.back() = t0 + 5000;  // now backwards, in the last packet
  const std::string b = TempPath("back.aedat4");
  ASSERT_TRUE(WriteAedat4Events(b, 3, PolicyEvents(t), nullptr, 346, 260, 8).ok());
  src = OpenLeft(b, &st, &begin);
  if (st.ok()) st = DrainCounting(src.get(), begin, &all, &reads);
  EXPECT_THAT(st.message(), HasSubstr(b + ": packet at byte "));
  EXPECT_THAT(st.message(), HasSubstr("goes back in time"));
  t.back() = t0 + 50000;  // in order, but outside the 346 x 260 sensor
  const std::string c = TempPath("outside.aedat4");
  ASSERT_TRUE(WriteAedat4Events(c, 0, PolicyEvents(t, 346), nullptr, 346, 260, 8).ok());
  src = OpenLeft(c, &st, &begin);
  if (st.ok()) st = DrainCounting(src.get(), begin, &all, &reads);
  EXPECT_THAT(st.message(), HasSubstr("pixel (346, 2) outside the 346 x 260 sensor"));
}

TEST(ReaderPolicyEventH5Layouts, TumvieAndM3edNameTheirDatasetWhenBackwardsAndJumpStrayStamps) {
  std::vector<int64_t> t;
  for (int i = 0; i < 30; ++i) t.push_back(1000 + 100 * (i / 3));
  t.push_back(1000 + 3000LL * 86400 * 1000000);  // 3000 days ahead
  const std::string m = TempPath("seq_data.h5");
  const EventStream ok = PolicyEvents(t);
  ASSERT_TRUE(WriteLayoutH5Events(m, {{M3edEventLayout(CameraSide::kLeft), &ok}}, true).ok());
  std::unique_ptr<Sequence> seq;
  DatasetConfig mono;
  ASSERT_TRUE(LoadDatasetConfig(std::string(EVTRACK_SOURCE_DIR) + "/configs/datasets/m3ed.yaml", &mono).ok());
  Status st = OpenM3edSequence(m, mono, &seq);
  ASSERT_TRUE(st.ok()) << st.message();
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
  EventStream all;
  int reads;
  ASSERT_TRUE(DrainCounting(src.get(), seq->t_begin_ns(), &all, &reads).ok());
  EXPECT_EQ(all.size(), t.size());
  EXPECT_LE(reads, 6);
  t.back() = t[t.size() - 2];  // (the writer indexes every millisecond)
  t[20] = 900;                 // backwards (TUM-VIE layout: events/t)
  const std::string v = TempPath("seq-events_left.h5");
  const EventStream back = PolicyEvents(t);
  ASSERT_TRUE(WriteLayoutH5Events(v, {{H5EventLayout(), &back}}, false).ok());
  DatasetConfig tumvie;
  ASSERT_TRUE(
      LoadDatasetConfig(std::string(EVTRACK_SOURCE_DIR) + "/configs/datasets/tumvie.yaml", &tumvie).ok());
  st = OpenTumvieSequence(v, tumvie, &seq);
  if (st.ok()) {
    ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
    st = DrainCounting(src.get(), seq->t_begin_ns(), &all, &reads);
  }
  EXPECT_THAT(st.message(), HasSubstr(v + ": dataset 'events/t' is not time-sorted"));
}

}  // namespace
}  // namespace evtrack
