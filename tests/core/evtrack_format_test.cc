// The project's sequence format: HDF5 events (DSEC layout) and depth in deflate
// and LZ4, calib.yaml, sequence folders. Suites whose names start with H5 run
// under the sanitizer build.
#include "core/io/evtrack_format.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/io/h5_depth.h"
#include "core/io/h5_events.h"
#include "core/io/h5_filters.h"
#include "core/io/project_calib.h"
#include "core/time.h"
#include "tests/test_files.h"

namespace evtrack {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string TempDir(const std::string& tag) { return test_files::FreshTempDir("fmt_" + tag); }
using test_files::ReadBytes;

// Whole-microsecond events from an epoch-scale start, with bursts and gaps.
EventStream RandomEvents(size_t n, int64_t t0_ns, uint64_t seed, int width = 346, int height = 260) {
  std::mt19937_64 rng(seed);
  EventStream s;
  int64_t t = t0_ns;
  for (size_t i = 0; i < n; ++i) {
    const uint64_t r = rng();
    t += (r % 7 == 0) ? static_cast<int64_t>(r % 3000) * 1000 : static_cast<int64_t>(r % 3) * 1000;
    s.Append(static_cast<uint16_t>(rng() % width), static_cast<uint16_t>(rng() % height), t, rng() & 1);
  }
  return s;
}

void ExpectSameEvents(const EventStream& a, const EventStream& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.t_ns()[i], b.t_ns()[i]) << i;
    ASSERT_EQ(a.x()[i], b.x()[i]) << i;
    ASSERT_EQ(a.y()[i], b.y()[i]) << i;
    ASSERT_EQ(a.polarity()[i], b.polarity()[i]) << i;
  }
}

TEST(H5Events, RoundTripIsExactAndSlicesAreExact) {
  const std::string dir = TempDir("rt");
  const int64_t t0 = 1600000000123456000LL;
  const EventStream ev = RandomEvents(200000, t0, 7);
  ASSERT_TRUE(WriteH5Events(dir + "/e.h5", ev).ok());
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(dir + "/e.h5", &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(r->size(), ev.size());
  EXPECT_EQ(r->t_begin_ns(), ev.t_front_ns());
  EXPECT_EQ(r->t_end_ns(), ev.t_back_ns());
  EXPECT_TRUE(r->has_ms_to_idx());
  // Read in uneven slices; every slice is exactly the events with t < end.
  EventStream back;
  int64_t end = t0;
  std::mt19937_64 rng(3);
  while (!r->Done()) {
    end += static_cast<int64_t>(rng() % 40000000);  // up to 40 ms, not on us boundaries
    const size_t before = back.size();
    ASSERT_TRUE(r->ReadUntil(end, &back).ok());
    EXPECT_EQ(back.size(), ev.LowerBound(end)) << "slice ending at " << end;
    EXPECT_GE(back.size(), before);
  }
  ExpectSameEvents(ev, back);
  // Seek uses ms_to_idx: first event at or after t.
  const int64_t mid = ev.t_ns()[ev.size() / 2] + 1;
  ASSERT_TRUE(r->Seek(mid).ok());
  EventStream tail;
  ASSERT_TRUE(r->ReadUntil(INT64_MAX, &tail).ok());
  EXPECT_EQ(tail.size(), ev.size() - ev.LowerBound(mid));
  EventCounts c;
  ASSERT_TRUE(r->CountPolarities(&c).ok());
  EXPECT_EQ(c.positive, ev.CountPositive());
  EXPECT_EQ(c.total, ev.size());
  fs::remove_all(dir);
}

TEST(H5Events, MsToIdxFollowsTheDsecDefinition) {
  const std::string dir = TempDir("ms");
  EventStream ev;
  const int64_t t0 = 5000000000LL;  // t_offset = 5 s
  for (int64_t us : {0, 10, 999, 1000, 1001, 3500, 3500, 7999}) ev.Append(1, 2, t0 + us * 1000, 1);
  ASSERT_TRUE(WriteH5Events(dir + "/e.h5", ev).ok());
  hid_t f = H5Fopen((dir + "/e.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t d = H5Dopen2(f, "ms_to_idx", H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  ASSERT_EQ(H5Sget_simple_extent_npoints(sp), 9);  // k = 0 .. floor(7999 / 1000) + 1
  std::vector<uint64_t> idx(9);
  H5Dread(d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, idx.data());
  EXPECT_EQ(idx, (std::vector<uint64_t>{0, 3, 5, 5, 7, 7, 7, 7, 8}));
  int64_t off = 0;
  hid_t o = H5Dopen2(f, "t_offset", H5P_DEFAULT);
  H5Dread(o, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &off);
  EXPECT_EQ(off, 5000000);
  H5Dclose(o);
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  fs::remove_all(dir);
}

TEST(H5Events, EmptyStreamRoundTrips) {
  const std::string dir = TempDir("empty");
  ASSERT_TRUE(WriteH5Events(dir + "/e.h5", EventStream(), 1600000000000000LL).ok());
  std::unique_ptr<H5EventReader> r;
  ASSERT_TRUE(H5EventReader::Open(dir + "/e.h5", &r).ok());
  EXPECT_EQ(r->size(), 0u);
  EXPECT_TRUE(r->Done());
  EXPECT_EQ(r->t_begin_ns(), 1600000000000000000LL);
  EventStream out;
  EXPECT_TRUE(r->ReadUntil(INT64_MAX, &out).ok());
  EXPECT_TRUE(out.empty());
  fs::remove_all(dir);
}

TEST(H5Events, SameInputGivesByteIdenticalFiles) {
  const std::string dir = TempDir("bytes");
  const EventStream ev = RandomEvents(50000, 1600000000000000000LL, 11);
  ASSERT_TRUE(WriteH5Events(dir + "/a.h5", ev).ok());
  sleep(1);  // object timestamps would differ now
  ASSERT_TRUE(WriteH5Events(dir + "/b.h5", ev).ok());
  EXPECT_EQ(ReadBytes(dir + "/a.h5"), ReadBytes(dir + "/b.h5"));
  fs::remove_all(dir);
}

TEST(H5Events, WriterRefusesUnsortedAndOutOfRangeTimes) {
  const std::string dir = TempDir("bad_w");
  H5EventWriter w;
  ASSERT_TRUE(w.Open(dir + "/e.h5", 1000).ok());
  EventStream a;
  a.Append(0, 0, 2000000, 1);
  a.Append(0, 0, 1500000, 1);
  const Status s = w.Append(a.All());
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("not time-sorted"));
  EventStream early;
  early.Append(0, 0, 999000, 1);  // before t_offset = 1000 us
  EXPECT_FALSE(w.Append(early.All()).ok());
  w.Close();
  fs::remove_all(dir);
}

// Writes a DSEC-like file by hand with one dataset altered.
void WriteCustom(const std::string& path, bool skip_p, bool x_as_float, bool short_y) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t g = H5Gcreate2(f, "events", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  auto write = [&](const char* name, hid_t type, hsize_t n) {
    hid_t sp = H5Screate_simple(1, &n, nullptr);
    hid_t d = H5Dcreate2(g, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    std::vector<double> zeros(n, 0.0);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
    H5Dclose(d);
    H5Sclose(sp);
  };
  write("x", x_as_float ? H5T_IEEE_F32LE : H5T_STD_U16LE, 10);
  write("y", H5T_STD_U16LE, short_y ? 9 : 10);
  write("t", H5T_STD_U32LE, 10);
  if (!skip_p) write("p", H5T_STD_U8LE, 10);
  H5Gclose(g);
  H5Fclose(f);
}

TEST(H5EventsDamaged, MissingDatasetIsNamed) {
  const std::string dir = TempDir("miss");
  WriteCustom(dir + "/e.h5", true, false, false);
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(dir + "/e.h5", &r);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr(dir + "/e.h5"));
  EXPECT_THAT(s.message(), HasSubstr("'events/p' is missing"));
  fs::remove_all(dir);
}

TEST(H5EventsDamaged, WrongTypeIsNamed) {
  const std::string dir = TempDir("type");
  WriteCustom(dir + "/e.h5", false, true, false);
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(dir + "/e.h5", &r);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("'events/x' has the wrong type"));
  fs::remove_all(dir);
}

TEST(H5EventsDamaged, LengthMismatchIsNamed) {
  const std::string dir = TempDir("len");
  WriteCustom(dir + "/e.h5", false, false, true);
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(dir + "/e.h5", &r);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("'events/y' has 9 elements"));
  fs::remove_all(dir);
}

TEST(H5EventsDamaged, TruncatedFileGivesAClearError) {
  const std::string dir = TempDir("trunc");
  ASSERT_TRUE(WriteH5Events(dir + "/e.h5", RandomEvents(300000, 0, 5)).ok());
  for (double frac : {0.5, 0.02}) {
    const std::string p = dir + "/cut.h5";
    fs::copy_file(dir + "/e.h5", p, fs::copy_options::overwrite_existing);
    fs::resize_file(p, static_cast<uintmax_t>(fs::file_size(p) * frac));
    std::unique_ptr<H5EventReader> r;
    Status s = H5EventReader::Open(p, &r);
    if (s.ok()) {  // header survived: reading must fail cleanly
      EventStream all;
      s = r->ReadUntil(INT64_MAX, &all);
    }
    ASSERT_FALSE(s.ok()) << "truncated to " << frac;
    EXPECT_THAT(s.message(), HasSubstr(p));
  }
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(dir + "/does_not_exist.h5", &r);
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("does_not_exist.h5"));
  fs::remove_all(dir);
}

TEST(H5Depth, RoundTripExactAndErrors) {
  const std::string dir = TempDir("depth");
  const int w = 17, h = 11;
  H5DepthWriter wr;
  ASSERT_TRUE(wr.Open(dir + "/d.h5", w, h).ok());
  std::vector<std::vector<float>> frames;
  for (int k = 0; k < 3; ++k) {
    std::vector<float> d(w * h);
    for (int i = 0; i < w * h; ++i) d[i] = (i % 5 == 0) ? 0.0f : 1.0f + 0.001f * i + k;
    frames.push_back(d);
    ASSERT_TRUE(wr.Append(1600000000000000000LL + k * 50000000LL, d.data()).ok());
  }
  EXPECT_FALSE(wr.Append(1600000000000000000LL, frames[0].data()).ok());  // stamps must increase
  ASSERT_TRUE(wr.Close().ok());
  std::unique_ptr<H5DepthReader> r;
  ASSERT_TRUE(H5DepthReader::Open(dir + "/d.h5", &r).ok());
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ(r->width(), w);
  EXPECT_EQ(r->height(), h);
  EXPECT_EQ(r->t_ns(2), 1600000000100000000LL);
  EXPECT_EQ(r->Nearest(1600000000060000000LL), 1u);
  std::vector<float> back;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(r->Read(k, &back).ok());
    EXPECT_EQ(back, frames[k]);
  }
  const Status s = r->Read(3, &back);
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("out of range"));
  // A file without t_ns.
  hid_t f = H5Fcreate((dir + "/bad.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hsize_t dims[3] = {1, 2, 2};
  hid_t sp = H5Screate_simple(3, dims, nullptr);
  H5Dclose(H5Dcreate2(f, "depth", H5T_IEEE_F32LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Sclose(sp);
  H5Fclose(f);
  const Status s2 = H5DepthReader::Open(dir + "/bad.h5", &r);
  EXPECT_FALSE(s2.ok());
  EXPECT_THAT(s2.message(), HasSubstr("'t_ns' is missing"));
  fs::remove_all(dir);
}

// ---- the LZ4 codec (filter 32004, the built-in sequence cache) beside
// deflate (every other file and every older cache), and h5::ReadPlan's check
// of chunks whose optional head filter was skipped.

// The filter ids of a dataset's pipeline, in write order.
std::vector<int> Pipeline(const std::string& file, const std::string& name) {
  std::vector<int> ids;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  const hid_t p = H5Dget_create_plist(d);
  for (int i = 0; i < H5Pget_nfilters(p); ++i) {
    unsigned flags = 0, config = 0;
    size_t n = 0;
    ids.push_back(H5Pget_filter2(p, i, &flags, &n, nullptr, 0, nullptr, &config));
  }
  H5Pclose(p);
  H5Dclose(d);
  H5Fclose(f);
  return ids;
}

EventStream ReadAll(const std::string& path) {
  std::unique_ptr<H5EventReader> r;
  const Status s = H5EventReader::Open(path, &r);
  EXPECT_TRUE(s.ok()) << s.message();
  EventStream all;
  if (!r) return all;
  // In 10 ms slices, as the odometry reads.
  for (int64_t t = r->t_begin_ns(); !r->Done(); t += 10000000) {
    const Status rs = r->ReadUntil(t, &all);
    EXPECT_TRUE(rs.ok()) << rs.message();
    if (!rs.ok()) break;
  }
  return all;
}

TEST(H5Codec, Lz4EventsRoundTripExactlyAndDeflateFilesStillRead) {
  EnsureEventFilters();
  const std::string dir = TempDir("codec_events");
  const EventStream ev = RandomEvents(200000, 1600000000000000000LL, 7);
  for (const H5Codec codec : {H5Codec::kDeflate, H5Codec::kLz4}) {
    const std::string path = dir + (codec == H5Codec::kLz4 ? "/lz4.h5" : "/deflate.h5");
    H5EventWriter w;
    ASSERT_TRUE(w.Open(path, 1600000000000000LL, codec).ok());
    ASSERT_TRUE(w.Append(ev.All()).ok());
    ASSERT_TRUE(w.Close().ok());
    const EventStream back = ReadAll(path);
    ASSERT_EQ(back.size(), ev.size());
    EXPECT_EQ(back.t_ns(), ev.t_ns());
    EXPECT_EQ(back.x(), ev.x());
    EXPECT_EQ(back.y(), ev.y());
    EXPECT_EQ(back.polarity(), ev.polarity());
  }
  // Shuffle (2) then the codec; polarity bytes without shuffle.
  EXPECT_THAT(Pipeline(dir + "/lz4.h5", "events/t"), ElementsAre(2, 32004));
  EXPECT_THAT(Pipeline(dir + "/lz4.h5", "events/p"), ElementsAre(32004));
  EXPECT_THAT(Pipeline(dir + "/deflate.h5", "events/t"), ElementsAre(2, 1));
  EXPECT_THAT(Pipeline(dir + "/deflate.h5", "events/p"), ElementsAre(1));
  // Deterministic: the same input gives the same bytes.
  ASSERT_TRUE(WriteH5Events(dir + "/a.h5", ev).ok());
  H5EventWriter w;
  ASSERT_TRUE(w.Open(dir + "/lz4_again.h5", 1600000000000000LL, H5Codec::kLz4).ok());
  ASSERT_TRUE(w.Append(ev.All()).ok());
  ASSERT_TRUE(w.Close().ok());
  EXPECT_EQ(ReadBytes(dir + "/lz4.h5"), ReadBytes(dir + "/lz4_again.h5"));
  fs::remove_all(dir);
}

TEST(H5Codec, Lz4DepthRoundTripsExactly) {
  const std::string dir = TempDir("codec_depth");
  const int W = 346, H = 260;
  std::vector<std::vector<float>> frames(3, std::vector<float>(W * H));
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < W * H; ++i) frames[k][i] = (i % 7 == 0) ? 0.0f : 1.0f + 0.001f * ((i * 13 + k) % 997);
  H5DepthWriter w;
  ASSERT_TRUE(w.Open(dir + "/d.h5", W, H, H5Codec::kLz4).ok());
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(w.Append(1000 + k, frames[k].data()).ok());
  ASSERT_TRUE(w.Close().ok());
  EXPECT_THAT(Pipeline(dir + "/d.h5", "depth"), ElementsAre(2, 32004));
  std::unique_ptr<H5DepthReader> r;
  ASSERT_TRUE(H5DepthReader::Open(dir + "/d.h5", &r).ok());
  ASSERT_EQ(r->size(), 3u);
  std::vector<float> d;
  for (int k = 2; k >= 0; --k) {
    ASSERT_TRUE(r->Read(k, &d).ok());
    EXPECT_EQ(d, frames[k]) << k;
    EXPECT_EQ(r->t_ns(k), 1000 + k);
  }
  fs::remove_all(dir);
}

// A dataset of `bytes` u8 under `pipeline` (shuffle and/or LZ4), one chunk;
// returns its stored chunk (what H5Dread_chunk gives).
std::string StoredChunk(const std::string& path, const std::vector<uint8_t>& data, H5Codec codec) {
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t dims[1] = {data.size()};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 1, dims);
  EXPECT_TRUE(AddCodec(dcpl, codec, 1, 1, path).ok());
  const hid_t d = H5Dcreate2(f, "d", H5T_STD_U8LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  const hsize_t off[1] = {0};
  hsize_t stored = 0;
  H5Dget_chunk_storage_size(d, off, &stored);
  std::string chunk(stored, '\0');
  uint32_t mask = 0;
  H5Dread_chunk(d, H5P_DEFAULT, off, &mask, &chunk[0]);
  EXPECT_EQ(mask, 0u);
  H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Fclose(f);
  return chunk;
}

uint64_t BigEndian(const std::string& s, size_t at, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = v << 8 | static_cast<uint8_t>(s[at + i]);
  return v;
}

TEST(H5Codec, Lz4ChunksAreTheHdfGroupPluginStream) {
  const std::string dir = TempDir("codec_stream");
  std::vector<uint8_t> data(5000);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i / 100);
  const std::string c = StoredChunk(dir + "/s.h5", data, H5Codec::kLz4);
  // 8-byte decoded size, 4-byte block size (the whole chunk), then the one
  // block's compressed size and its bytes.
  ASSERT_GE(c.size(), 16u);
  EXPECT_EQ(BigEndian(c, 0, 8), 5000u);
  EXPECT_EQ(BigEndian(c, 8, 4), 5000u);
  EXPECT_EQ(BigEndian(c, 12, 4) + 16, c.size());
  EXPECT_LT(c.size(), 1000u);  // it compresses
  // Incompressible data: the block is stored raw inside the stream.
  std::mt19937 rng(3);
  for (uint8_t& b : data) b = static_cast<uint8_t>(rng());
  const std::string raw = StoredChunk(dir + "/r.h5", data, H5Codec::kLz4);
  ASSERT_EQ(raw.size(), 16u + 5000u);
  EXPECT_EQ(BigEndian(raw, 12, 4), 5000u);
  EXPECT_EQ(raw.substr(16), std::string(data.begin(), data.end()));
  fs::remove_all(dir);
}

// Replaces chunk 0 of dataset `name` with `bytes` stored under filter mask
// `mask` (bit i: filter i skipped).
void WriteChunk(const std::string& path, const std::string& name, uint32_t mask, const std::string& bytes) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  const hsize_t off[1] = {0};
  EXPECT_GE(H5Dwrite_chunk(d, H5P_DEFAULT, mask, off, bytes.size(), bytes.data()), 0);
  H5Dclose(d);
  H5Fclose(f);
}

TEST(H5Codec, DamagedLz4ChunksAreErrorsNamingTheFileAndDataset) {
  const std::string dir = TempDir("codec_damaged");
  const EventStream ev = RandomEvents(100000, 1600000000000000000LL, 9);
  const std::string path = dir + "/e.h5";
  H5EventWriter w;
  ASSERT_TRUE(w.Open(path, 1600000000000000LL, H5Codec::kLz4).ok());
  ASSERT_TRUE(w.Append(ev.All()).ok());
  ASSERT_TRUE(w.Close().ok());
  // The stored first chunk of events/p (LZ4 alone) and of events/x (shuffle + LZ4).
  std::string p0, x0;
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    for (auto [name, out] : {std::pair<const char*, std::string*>{"events/p", &p0}, {"events/x", &x0}}) {
      const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
      const hsize_t off[1] = {0};
      hsize_t n = 0;
      H5Dget_chunk_storage_size(d, off, &n);
      out->resize(n);
      uint32_t mask = 0;
      H5Dread_chunk(d, H5P_DEFAULT, off, &mask, &(*out)[0]);
      H5Dclose(d);
    }
    H5Fclose(f);
  }
  struct Case {
    const char* what;
    const char* dataset;
    std::string bytes;
  };
  std::vector<Case> cases;
  std::string garbage = p0;
  for (size_t i = 16; i < garbage.size(); i += 3) garbage[i] = static_cast<char>(0xff);
  cases.push_back({"corrupt LZ4 block", "events/p", garbage});
  std::string short_p = p0;  // header: decodes to 100 bytes fewer than the chunk
  short_p[6] = static_cast<char>(static_cast<uint8_t>(short_p[6]) - 1);
  cases.push_back({"short decoded size", "events/p", short_p});
  std::string short_x = x0;
  short_x[6] = static_cast<char>(static_cast<uint8_t>(short_x[6]) - 1);
  cases.push_back({"short decoded size under shuffle", "events/x", short_x});
  cases.push_back({"truncated stream", "events/p", p0.substr(0, p0.size() / 2)});
  for (const Case& c : cases) {
    fs::copy_file(path, dir + "/bad.h5", fs::copy_options::overwrite_existing);
    WriteChunk(dir + "/bad.h5", c.dataset, 0, c.bytes);
    std::unique_ptr<H5EventReader> r;
    Status s = H5EventReader::Open(dir + "/bad.h5", &r);
    ASSERT_TRUE(s.ok()) << c.what << ": " << s.message();  // events/t is intact
    EventStream out;
    s = r->ReadIndexRange(0, 1000, &out);
    ASSERT_FALSE(s.ok()) << c.what;
    EXPECT_THAT(s.message(), HasSubstr(dir + "/bad.h5")) << c.what;
    EXPECT_THAT(s.message(), HasSubstr(c.dataset)) << c.what;
    EXPECT_EQ(out.size(), 0u) << c.what;
  }
  fs::remove_all(dir);
}

// One u16 dataset of 1000 elements (one chunk) under shuffle + LZ4, its
// chunk replaced by `bytes` stored with filter mask `mask`; h5::Read's
// result and the values read.
int ReadReplaced(const std::string& path, uint32_t mask, const std::string& bytes, std::vector<uint16_t>* v) {
  {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[1] = {1000};
    const hid_t space = H5Screate_simple(1, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, dims);
    EXPECT_TRUE(AddCodec(dcpl, H5Codec::kLz4, 2, 1, path).ok());
    const hid_t d = H5Dcreate2(f, "d", H5T_STD_U16LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    const hsize_t off[1] = {0};
    EXPECT_GE(H5Dwrite_chunk(d, H5P_DEFAULT, mask, off, bytes.size(), bytes.data()), 0);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(f);
  }
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, "d", H5P_DEFAULT);
  v->assign(1000, 0);
  h5::ReadPlan plan(d);
  const int r = h5::Read(d, &plan, H5T_NATIVE_UINT16, H5S_ALL, H5S_ALL, v->data());
  H5Dclose(d);
  H5Fclose(f);
  return r;
}

TEST(H5ReadPlan, ChunksWhoseHeadFilterWasSkippedAreCheckedToo) {
  h5::SilenceErrors();
  ASSERT_TRUE(RegisterLz4Filter());
  const std::string dir = TempDir("codec_plan");
  std::vector<uint8_t> raw(2000);  // 1000 little-endian u16, not shuffled
  for (size_t i = 0; i < raw.size(); ++i) raw[i] = static_cast<uint8_t>(i % 2 == 0 ? i / 2 % 251 : 0);
  const std::string full = StoredChunk(dir + "/full.h5", raw, H5Codec::kLz4);
  const std::string half =
      StoredChunk(dir + "/half.h5", std::vector<uint8_t>(raw.begin(), raw.begin() + 1000), H5Codec::kLz4);
  std::vector<uint16_t> v;
  std::vector<uint16_t> want(1000);
  for (int i = 0; i < 1000; ++i) want[i] = static_cast<uint16_t>(i % 251);
  // Shuffle skipped (mask bit 0), LZ4 applied: LZ4 decodes last.
  ASSERT_GE(ReadReplaced(dir + "/a.h5", 1u, full, &v), 0);
  EXPECT_EQ(v, want);
  // The same with an LZ4 stream of half the chunk: refused, not read past.
  EXPECT_LT(ReadReplaced(dir + "/b.h5", 1u, half, &v), 0);
  // Every filter skipped: stored as it is, read when it has the chunk's size.
  ASSERT_GE(ReadReplaced(dir + "/c.h5", 3u, std::string(raw.begin(), raw.end()), &v), 0);
  EXPECT_EQ(v, want);
  EXPECT_LT(ReadReplaced(dir + "/d.h5", 3u, std::string(raw.begin(), raw.begin() + 1000), &v), 0);
  // Nothing skipped: the plain case, and a short LZ4 stream under shuffle.
  EXPECT_LT(ReadReplaced(dir + "/e.h5", 0u, half, &v), 0);
  fs::remove_all(dir);
}

TEST(CalibYaml, RoundTripsRectifiedAndRawRigs) {
  const std::string dir = TempDir("calib");
  StereoRig a = StereoRig::Rectified(346, 260, 200, 173, 130, 0.15);
  ASSERT_TRUE(WriteProjectCalib(dir + "/a.yaml", a).ok());
  StereoRig a2;
  Status s = ReadProjectCalib(dir + "/a.yaml", &a2);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(a2.events_rectified);
  EXPECT_TRUE(a2.has_right);
  EXPECT_EQ(a2.rectified.width, 346);
  EXPECT_DOUBLE_EQ(a2.rectified.fx, 200);
  EXPECT_DOUBLE_EQ(a2.rectified.cy, 130);
  EXPECT_NEAR(a2.baseline_m, 0.15, 1e-15);
  EXPECT_NEAR((a2.T_right_left.translation() - Eigen::Vector3d(-0.15, 0, 0)).norm(), 0, 1e-15);

  StereoRig b;
  b.left.width = b.right.width = 346;
  b.left.height = b.right.height = 260;
  b.left.fx = 226.38, b.left.fy = 226.15, b.left.cx = 173.6, b.left.cy = 133.7;
  b.left.distortion = DistortionModel::kEquidistant;
  b.left.coeffs = {-0.048, 0.011, -0.03, 0.01};
  b.right = b.left;
  b.right.cx = 174.2;
  b.T_right_left = SE3(ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.005)), Eigen::Vector3d(-0.1, 0.001, 0.002));
  ASSERT_TRUE(b.ComputeRectification().ok());
  ASSERT_TRUE(WriteProjectCalib(dir + "/b.yaml", b).ok());
  StereoRig b2;
  s = ReadProjectCalib(dir + "/b.yaml", &b2);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_FALSE(b2.events_rectified);
  EXPECT_EQ(b2.left.distortion, DistortionModel::kEquidistant);
  EXPECT_EQ(b2.left.coeffs, b.left.coeffs);
  EXPECT_NEAR((b2.R_rect_right - b.R_rect_right).norm(), 0, 1e-12);
  EXPECT_NEAR((b2.T_right_left.matrix() - b.T_right_left.matrix()).norm(), 0, 1e-12);
  EXPECT_NEAR(b2.baseline_m, b.baseline_m, 1e-12);
  EXPECT_NEAR(b2.rectified.fx, b.rectified.fx, 1e-12);
  // Same pixel mapping after the round trip.
  const Eigen::Vector2d px(40.5, 200.25);
  EXPECT_NEAR((b2.RectifyPixel(CameraSide::kRight, px) - b.RectifyPixel(CameraSide::kRight, px)).norm(), 0,
              1e-9);
  fs::remove_all(dir);
}

TEST(CalibYaml, ErrorsNameTheFileAndTheKey) {
  const std::string dir = TempDir("calib_bad");
  StereoRig rig = StereoRig::Rectified(346, 260, 200, 173, 130, 0.15);
  std::string text = ProjectCalibYaml(rig);
  auto expect_error = [&](const std::string& yaml, const std::string& key) {
    std::ofstream(dir + "/c.yaml") << yaml;
    StereoRig out;
    const Status s = ReadProjectCalib(dir + "/c.yaml", &out);
    ASSERT_FALSE(s.ok()) << key;
    EXPECT_THAT(s.message(), HasSubstr(dir + "/c.yaml"));
    EXPECT_THAT(s.message(), HasSubstr(key));
  };
  std::string t1 = text;
  t1.replace(t1.find("intrinsics: [200"), 16, "intrinsics: [ten");
  expect_error(t1, "cameras.left.intrinsics");
  expect_error(text + "colour: blue\n", "colour");
  std::string t2 = text;
  t2.replace(t2.find("distortion_model: none"), 22, "distortion_model: fisheye9");
  expect_error(t2, "distortion_model");
  fs::remove_all(dir);
}

// A tiny sequence written through SequenceFolderWriter.
std::string WriteTinyFolder(const std::string& dir, EventStream* left, EventStream* right, Trajectory* gt) {
  const StereoRig rig = StereoRig::Rectified(64, 48, 50, 32, 24, 0.1);
  const int64_t t0 = 1600000000000000000LL;
  *left = RandomEvents(30000, t0, 21, 64, 48);  // inside the sensor: readers check it
  *right = RandomEvents(25000, t0, 22, 64, 48);
  for (int k = 0; k <= 200; ++k)
    gt->Append(t0 + k * 5000000LL,
               SE3(ExpSO3(Eigen::Vector3d(0, 0.001 * k, 0)), Eigen::Vector3d(0.01 * k, 0, 0)));
  SequenceFolderWriter w;
  EXPECT_TRUE(w.Open(dir, rig, t0, true).ok());
  // In two chunks, like a streaming producer.
  const size_t half = left->size() / 2;
  EXPECT_TRUE(w.AppendEvents(CameraSide::kLeft, left->SliceIndex(0, half)).ok());
  EXPECT_TRUE(w.AppendEvents(CameraSide::kLeft, left->SliceIndex(half, left->size())).ok());
  EXPECT_TRUE(w.AppendEvents(CameraSide::kRight, right->All()).ok());
  std::vector<float> depth(64 * 48, 2.0f);
  for (int k = 0; k <= 20; ++k) EXPECT_TRUE(w.AppendDepth(t0 + k * 50000000LL, depth.data()).ok());
  YAML::Node src;
  src["note"] = "unit test";
  const int64_t t_end = std::max(left->t_back_ns(), right->t_back_ns());
  EXPECT_TRUE(w.Finish("tiny", t_end, *gt, src).ok());
  return dir;
}

TEST(SequenceFolder, WritesAndOpensThroughTheRegistry) {
  const std::string dir = TempDir("folder") + "/tiny";
  EventStream left, right;
  Trajectory gt;
  WriteTinyFolder(dir, &left, &right, &gt);
  std::unique_ptr<Sequence> seq;
  const Status s = OpenSequence(dir, SequenceOpenOptions(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->format(), "evtrack");
  EXPECT_EQ(seq->name(), "tiny");
  EXPECT_EQ(seq->t_begin_ns(), 1600000000000000000LL);
  EXPECT_TRUE(seq->has_right());
  EXPECT_TRUE(seq->has_depth());
  ASSERT_NE(seq->groundtruth(), nullptr);
  EXPECT_EQ(seq->groundtruth()->size(), gt.size());
  EventCounts c;
  ASSERT_TRUE(seq->KnownEventCounts(CameraSide::kLeft, &c));
  EXPECT_EQ(c.total, left.size());
  EXPECT_EQ(c.positive, left.CountPositive());
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kRight, &src).ok());
  EventStream back;
  for (int64_t t = seq->t_begin_ns(); !src->Done(); t += 100000000LL)
    ASSERT_TRUE(src->ReadUntil(t, &back).ok());
  ExpectSameEvents(right, back);
  EXPECT_EQ(seq->rig().rectified.fx, 50);
  std::unique_ptr<DepthSource> depth;
  ASSERT_TRUE(seq->OpenDepth(&depth).ok());
  EXPECT_EQ(depth->size(), 21u);
  fs::remove_all(fs::path(dir).parent_path());
}

TEST(SequenceFolder, WriteSequenceFolderCopiesASliceExactly) {
  const std::string base = TempDir("slice");
  EventStream left, right;
  Trajectory gt;
  WriteTinyFolder(base + "/src", &left, &right, &gt);
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenSequence(base + "/src", SequenceOpenOptions(), &seq).ok());
  const int64_t t0 = seq->t_begin_ns() + 123456789, t1 = seq->t_begin_ns() + 654321000;
  Status s = WriteSequenceFolder(*seq, base + "/out", t0, t1);
  ASSERT_TRUE(s.ok()) << s.message();
  std::unique_ptr<Sequence> out;
  ASSERT_TRUE(OpenSequence(base + "/out", SequenceOpenOptions(), &out).ok());
  EXPECT_EQ(out->t_begin_ns(), t0);
  EXPECT_EQ(out->t_end_ns(), t1);
  std::unique_ptr<EventSource> src;
  const Status so = out->OpenEvents(CameraSide::kLeft, &src);
  ASSERT_TRUE(so.ok()) << so.message();
  EventStream back;
  ASSERT_TRUE(src->ReadUntil(INT64_MAX, &back).ok());
  EventStream expect;
  expect.Append(left.SliceTime(t0, t1));
  ExpectSameEvents(expect, back);
  EventCounts c;
  ASSERT_TRUE(out->KnownEventCounts(CameraSide::kRight, &c));
  EXPECT_EQ(c.total, right.SliceTime(t0, t1).size);
  ASSERT_NE(out->groundtruth(), nullptr);
  for (const StampedPose& p : out->groundtruth()->poses()) {
    EXPECT_GE(p.t_ns, t0);
    EXPECT_LE(p.t_ns, t1);
  }
  std::unique_ptr<DepthSource> d;
  ASSERT_TRUE(out->OpenDepth(&d).ok());
  EXPECT_EQ(d->size(), 11u);  // frames at 150, 200, ..., 650 ms
  // The whole sequence (t1 past the end) keeps every event.
  s = WriteSequenceFolder(*seq, base + "/all", INT64_MIN, INT64_MAX);
  ASSERT_TRUE(s.ok()) << s.message();
  std::unique_ptr<Sequence> all;
  ASSERT_TRUE(OpenSequence(base + "/all", SequenceOpenOptions(), &all).ok());
  ASSERT_TRUE(all->KnownEventCounts(CameraSide::kLeft, &c));
  EXPECT_EQ(c.total, left.size());
  fs::remove_all(base);
}

TEST(SequenceFolder, DamagedFolderErrorsNameTheFile) {
  const std::string base = TempDir("dmg");
  EventStream left, right;
  Trajectory gt;
  WriteTinyFolder(base + "/s", &left, &right, &gt);
  fs::remove(base + "/s/events/right.h5");
  std::unique_ptr<Sequence> seq;
  Status s = OpenSequence(base + "/s", SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("events/right.h5"));
  std::ofstream(base + "/s/sequence.yaml") << "format: evtrack\nt_begin: soon\nt_end: 2.0\n";
  s = OpenSequence(base + "/s", SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("sequence.yaml"));
  EXPECT_THAT(s.message(), HasSubstr("t_begin"));
  fs::remove_all(base);
}

}  // namespace
}  // namespace evtrack
