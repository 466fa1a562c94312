// TUM-VIE and M3ED HDF5 layouts, the LZF filter evtrack registers, and the
// error for a filter HDF5 cannot load.
#include "core/io/event_h5_datasets.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/io/h5_events.h"
#include "core/io/h5_filters.h"
#include "core/io/h5_unknown.h"

namespace evtrack {
namespace {

std::string Dir(const std::string& name) {
  const std::string d = std::string(::testing::TempDir()) + "/evtrack_h5ds_" + name;
  ::mkdir(d.c_str(), 0755);
  return d;
}

// A chunked 1-D dataset, with filter `filter` (0: none) and its cd_values.
void Write1D(hid_t file, const std::string& name, hid_t type, const void* data, hsize_t n,
             unsigned filter = 0, std::vector<unsigned> cd = {}) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  const hsize_t chunk = std::max<hsize_t>(1, std::min<hsize_t>(n, 4096));
  H5Pset_chunk(dcpl, 1, &chunk);
  if (filter) {
    ASSERT_GE(H5Pset_filter(dcpl, filter, H5Z_FLAG_OPTIONAL, cd.size(), cd.data()), 0);
  }
  const hsize_t dims = n;
  hid_t space = H5Screate_simple(1, &dims, nullptr);
  hid_t ds = H5Dcreate2(file, name.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT);
  ASSERT_GE(ds, 0) << name;
  ASSERT_GE(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0);
  H5Dclose(ds);
  H5Sclose(space);
  H5Pclose(dcpl);
  H5Pclose(lcpl);
}

void WriteString(hid_t file, const std::string& name, const std::string& value) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size());
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t ds = H5Dcreate2(file, name.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.data());
  H5Dclose(ds);
  H5Sclose(space);
  H5Tclose(type);
  H5Pclose(lcpl);
}

struct Events {
  std::vector<uint16_t> x, y;
  std::vector<int64_t> t;
  std::vector<uint8_t> p;
};

Events MakeEvents(int n, int seed, int width, int height) {
  std::mt19937 rng(seed);
  Events e;
  int64_t t = 10;
  for (int i = 0; i < n; ++i) {
    t += rng() % 3;
    e.x.push_back(static_cast<uint16_t>(rng() % width));
    e.y.push_back(static_cast<uint16_t>(rng() % height));
    e.t.push_back(t);
    e.p.push_back(rng() & 1);
  }
  return e;
}

void WriteEvents(hid_t f, const std::string& prefix, const Events& e, unsigned filter,
                 std::vector<unsigned> cd) {
  const hsize_t n = e.t.size();
  Write1D(f, prefix + "x", H5T_NATIVE_UINT16, e.x.data(), n, filter, cd);
  Write1D(f, prefix + "y", H5T_NATIVE_UINT16, e.y.data(), n, filter, cd);
  Write1D(f, prefix + "t", H5T_NATIVE_INT64, e.t.data(), n, filter, cd);
  Write1D(f, prefix + "p", H5T_NATIVE_UINT8, e.p.data(), n, filter, cd);
}

void ExpectSameEvents(const Sequence& seq, CameraSide side, const Events& want) {
  std::unique_ptr<EventSource> src;
  const Status s = seq.OpenEvents(side, &src);
  ASSERT_TRUE(s.ok()) << s.message();
  EventStream got;
  ASSERT_TRUE(src->ReadUntil(INT64_MAX, &got).ok());
  ASSERT_EQ(got.size(), want.t.size());
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].x, want.x[i]) << i;
    ASSERT_EQ(got[i].y, want.y[i]) << i;
    ASSERT_EQ(got[i].t_ns, want.t[i] * 1000) << i;
    ASSERT_EQ(got[i].polarity, want.p[i]) << i;
  }
}

TEST(LzfFilter, HandWrittenStream) {
  // Literal run "abc" (control 2 = 3 bytes), then a back reference of 6 bytes
  // at distance 3 (control (6 - 2) << 5, offset byte 2).
  const uint8_t in[] = {0x02, 'a', 'b', 'c', 0x80, 0x02};
  std::string out;
  ASSERT_TRUE(LzfFilterForTest(true, in, sizeof(in), 9, &out).ok());
  EXPECT_EQ(out, "abcabcabc");
  // Without the chunk size the filter grows its buffer until the data fit.
  ASSERT_TRUE(LzfFilterForTest(true, in, sizeof(in), 0, &out).ok());
  EXPECT_EQ(out, "abcabcabc");
  // A literal run past the end of the input, a reference before the start.
  const uint8_t bad1[] = {0x05, 'a'};
  EXPECT_FALSE(LzfFilterForTest(true, bad1, sizeof(bad1), 16, &out).ok());
  const uint8_t bad2[] = {0x00, 'a', 0x80, 0x09};
  EXPECT_FALSE(LzfFilterForTest(true, bad2, sizeof(bad2), 16, &out).ok());
  // Compress then decompress.
  std::string text(5000, 'x');
  for (size_t i = 0; i < text.size(); i += 7) text[i] = static_cast<char>('a' + i % 13);
  std::string packed, unpacked;
  ASSERT_TRUE(
      LzfFilterForTest(false, reinterpret_cast<const uint8_t*>(text.data()), text.size(), 0, &packed).ok());
  EXPECT_LT(packed.size(), text.size() / 2);
  ASSERT_TRUE(LzfFilterForTest(true, reinterpret_cast<const uint8_t*>(packed.data()), packed.size(),
                               static_cast<unsigned>(text.size()), &unpacked)
                  .ok());
  EXPECT_EQ(unpacked, text);
}

std::string WriteM3ed(const std::string& dir, Events* left, Events* right, bool with_calib) {
  EXPECT_TRUE(RegisterLzfFilter());
  const std::string path = dir + "/car_urban_day_data.h5";
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  *left = MakeEvents(20000, 1, 1280, 720);
  *right = MakeEvents(15000, 2, 1280, 720);
  // h5py's cd_values: filter version 4, h5py version, chunk bytes (0 here:
  // the filter sizes its output itself).
  WriteEvents(f, "prophesee/left/", *left, kH5FilterLzf, {4, 0, 0});
  WriteEvents(f, "prophesee/right/", *right, kH5FilterLzf, {4, 0, 0});
  if (with_calib) {
    for (int s = 0; s < 2; ++s) {
      const std::string g = std::string("prophesee/") + (s == 0 ? "left" : "right") + "/calib/";
      const double intr[4] = {1030.0 + s, 1031.0 + s, 640.5, 360.5};
      const double res[2] = {1280, 720};
      const double dist[4] = {-0.05, 0.08, 0.0003 * s, -0.0002};
      double T[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
      if (s == 1) T[3] = -0.12;  // left -> right: the right camera sits 12 cm to the left's right
      Write1D(f, g + "intrinsics", H5T_NATIVE_DOUBLE, intr, 4);
      Write1D(f, g + "resolution", H5T_NATIVE_DOUBLE, res, 2);
      Write1D(f, g + "distortion_coeffs", H5T_NATIVE_DOUBLE, dist, 4);
      Write1D(f, g + "T_to_prophesee_left", H5T_NATIVE_DOUBLE, T, 16);
      WriteString(f, g + "distortion_model", "radtan");
    }
  }
  H5Fclose(f);
  return path;
}

TEST(M3ed, LzfCompressedStereoWithItsCalibration) {
  Events left, right;
  const std::string path = WriteM3ed(Dir("m3ed"), &left, &right, true);
  {  // The chunks are really LZF-compressed.
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t ds = H5Dopen2(f, "prophesee/left/t", H5P_DEFAULT);
    EXPECT_LT(H5Dget_storage_size(ds), left.t.size() * 8 / 2);
    H5Dclose(ds);
    H5Fclose(f);
  }
  std::unique_ptr<Sequence> seq;
  const Status s = OpenSequence(path, SequenceOpenOptions(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->format(), "m3ed");
  EXPECT_TRUE(seq->has_right());
  EXPECT_EQ(seq->rig().left.width, 1280);
  EXPECT_EQ(seq->rig().left.distortion, DistortionModel::kRadTan);
  EXPECT_DOUBLE_EQ(seq->rig().right.fx, 1031.0);
  EXPECT_NEAR(seq->rig().baseline_m, 0.12, 1e-6);
  ExpectSameEvents(*seq, CameraSide::kLeft, left);
  ExpectSameEvents(*seq, CameraSide::kRight, right);
}

// A filter nobody provides: the error names it, the dataset and the file.
TEST(H5Filters, MissingFilterIsNamedWithItsPackage) {
  const H5Z_filter_t kId = 32123;
  static const H5Z_class2_t kIdentity = {
      H5Z_CLASS_T_VERS,
      kId,
      1,
      1,
      "identity (test)",
      nullptr,
      nullptr,
      [](unsigned, size_t, const unsigned*, size_t n, size_t*, void**) { return n; }};
  ASSERT_GE(H5Zregister(&kIdentity), 0);
  Events left, right;
  const std::string dir = Dir("missing");
  const std::string path = dir + "/x_data.h5";
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  left = MakeEvents(100, 3, 640, 480);
  WriteEvents(f, "prophesee/left/", left, kId, {});
  H5Fclose(f);
  ASSERT_GE(H5Zunregister(kId), 0);
  std::unique_ptr<Sequence> seq;
  const Status s = OpenSequence(path, SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path + ": dataset 'prophesee/left/x' is compressed with HDF5 filter 32123"),
            std::string::npos)
      << s.message();
  EXPECT_NE(H5FilterPackage(32001).find("hdf5-filter-plugin-blosc-serial"), std::string::npos);
  EXPECT_NE(H5FilterPackage(32000).find("liblzf-dev"), std::string::npos);
}

const char kTumvieJson[] = R"({"value0": {
  "T_imu_cam": [
    {"px": 0.0, "py": 0.0, "pz": 0.0, "qx": 0.0, "qy": 0.0, "qz": 0.0, "qw": 1.0},
    {"px": 0.1, "py": 0.0, "pz": 0.0, "qx": 0.0, "qy": 0.0, "qz": 0.0, "qw": 1.0},
    {"px": 0.02, "py": 0.01, "pz": 0.0, "qx": 0.0, "qy": 0.0, "qz": 0.0, "qw": 1.0},
    {"px": 0.13, "py": 0.01, "pz": 0.0, "qx": 0.0, "qy": 0.0, "qz": 0.0, "qw": 1.0}],
  "intrinsics": [
    {"camera_type": "kb4", "intrinsics": {"fx": 750, "fy": 750, "cx": 512, "cy": 512, "k1": 0, "k2": 0, "k3": 0, "k4": 0}},
    {"camera_type": "kb4", "intrinsics": {"fx": 750, "fy": 750, "cx": 512, "cy": 512, "k1": 0, "k2": 0, "k3": 0, "k4": 0}},
    {"camera_type": "kb4", "intrinsics": {"fx": 1050.5, "fy": 1049.9, "cx": 640.2, "cy": 362.1,
      "k1": -0.048, "k2": 0.019, "k3": -0.027, "k4": 0.017}},
    {"camera_type": "CAMTYPE", "intrinsics": {"fx": 1052.1, "fy": 1051.3, "cx": 635.7, "cy": 359.2,
      "k1": -0.046, "k2": 0.015, "k3": -0.022, "k4": 0.013}}],
  "resolution": [[1024, 1024], [1024, 1024], [1280, 720], [1280, 720]]}})";

std::string WriteTumvie(const std::string& dir, Events* left, Events* right, const std::string& camtype) {
  std::string json = kTumvieJson;
  json.replace(json.find("CAMTYPE"), 7, camtype);
  std::ofstream(dir + "/camera-calibrationA.json") << json;
  for (int s = 0; s < 2; ++s) {
    Events& e = s == 0 ? *left : *right;
    e = MakeEvents(8000 + 1000 * s, 10 + s, 1280, 720);
    const std::string path = dir + "/mocap-desk-events_" + (s == 0 ? "left" : "right") + ".h5";
    hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    WriteEvents(f, "events/", e, 0, {});
    std::vector<uint64_t> ms;
    for (size_t i = 0; i < e.t.size(); ++i)
      while (static_cast<int64_t>(ms.size()) * 1000 <= e.t[i]) ms.push_back(i);
    ms.push_back(e.t.size());
    Write1D(f, "ms_to_idx", H5T_NATIVE_UINT64, ms.data(), ms.size());
    H5Fclose(f);
  }
  return dir + "/mocap-desk-events_left.h5";
}

TEST(Tumvie, StereoWithBasaltCalibrationFoundNextToTheFiles) {
  Events left, right;
  const std::string path = WriteTumvie(Dir("tumvie"), &left, &right, "kb4");
  std::unique_ptr<Sequence> seq;
  const Status s = OpenSequence(path, SequenceOpenOptions(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->format(), "tumvie");
  EXPECT_TRUE(seq->has_right());
  const StereoRig& rig = seq->rig();
  EXPECT_EQ(rig.left.distortion, DistortionModel::kEquidistant);
  EXPECT_DOUBLE_EQ(rig.left.fx, 1050.5);
  EXPECT_DOUBLE_EQ(rig.right.cx, 635.7);
  EXPECT_DOUBLE_EQ(rig.left.coeffs[3], 0.017);
  // T_right_left = T_imu_cam3^-1 T_imu_cam2: the left camera is 11 cm to the right camera's -x.
  EXPECT_NEAR(rig.T_right_left.translation().x(), -0.11, 1e-12);
  EXPECT_NEAR(rig.baseline_m, 0.11, 1e-3);
  EXPECT_EQ(seq->t_begin_ns(), std::min(left.t.front(), right.t.front()) * 1000);
  ExpectSameEvents(*seq, CameraSide::kLeft, left);
  ExpectSameEvents(*seq, CameraSide::kRight, right);
}

TEST(Tumvie, MocapGroundTruthInMicroseconds) {
  Events left, right;
  const std::string dir = Dir("tumvie_mocap");
  const std::string path = WriteTumvie(dir, &left, &right, "kb4");
  // mocap_data.txt as TUM-VIE ships it: microsecond stamps, a '#' header.
  std::ofstream(dir + "/mocap_data.txt") << "# timestamp[us] tx ty tz qx qy qz qw\n"
                                         << "10.5 0 0 0 0 0 0 1\n18.0005 1 0 0 0 0 0 1\n"
                                         << "1637000000123456 2 0 0 0 0 0 1\n";
  std::ofstream(dir + "/d.yaml") << "groundtruth: {file: mocap_data.txt, stamp_unit: us}\n";
  SequenceOpenOptions o;
  o.dataset_config = dir + "/d.yaml";
  std::unique_ptr<Sequence> seq;
  Status s = OpenSequence(path, o, &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  const Trajectory* gt = seq->groundtruth();
  ASSERT_NE(gt, nullptr);
  ASSERT_EQ(gt->size(), 3u);
  EXPECT_EQ(gt->poses()[0].t_ns, 10500);
  EXPECT_EQ(gt->poses()[1].t_ns, 18001);  // 18.0005 us: rounded to the ns
  EXPECT_EQ(gt->poses()[2].t_ns, 1637000000123456000LL);
  std::ofstream(dir + "/d.yaml") << "groundtruth: {file: mocap_data.txt, stamp_unit: usec}\n";
  s = OpenSequence(path, o, &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("stamp_unit"), std::string::npos) << s.message();
  // Seconds (the default) cannot hold epoch microseconds: the line is named.
  std::ofstream(dir + "/d.yaml") << "groundtruth: {file: mocap_data.txt}\n";
  s = OpenSequence(path, o, &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("mocap_data.txt:4: bad timestamp"), std::string::npos) << s.message();
}

TEST(Tumvie, BadCalibrationNamesTheKey) {
  Events left, right;
  const std::string path = WriteTumvie(Dir("tumvie_bad"), &left, &right, "ds");
  std::unique_ptr<Sequence> seq;
  const Status s = OpenSequence(path, SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("camera-calibrationA.json: key 'value0.intrinsics[3]'.camera_type: 'ds'"),
            std::string::npos)
      << s.message();
  std::ofstream(Dir("tumvie_bad") + "/camera-calibrationA.json") << "{\"value0\": {\"intrinsics\": []}}";
  const Status s2 = OpenSequence(path, SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s2.ok());
  EXPECT_NE(s2.message().find("missing or wrong key"), std::string::npos) << s2.message();
}

TEST(EventH5Configs, TumvieAndM3edConfigsLoad) {
  for (const char* name : {"tumvie", "m3ed"}) {
    DatasetConfig c;
    const Status s =
        LoadDatasetConfig(std::string(EVTRACK_SOURCE_DIR) + "/configs/datasets/" + name + ".yaml", &c);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(c.name, name);
    EXPECT_EQ(c.sensor_width, 1280);
  }
}

TEST(EventH5Configs, GroundTruthOffsetIsExactAndBounded) {
  // A sensor clock from 0 (RAW, TUM-VIE) against Unix-time ground truth.
  const std::string path = Dir("offset") + "/d.yaml";
  auto load = [&](const std::string& value, DatasetConfig* c) {
    std::ofstream(path) << "groundtruth:\n  time_offset_s: " << value << "\n";
    return LoadDatasetConfig(path, c);
  };
  DatasetConfig c;
  Status s = load("-1600000000.123456789", &c);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(c.groundtruth_time_offset_ns, -1600000000123456789LL);
  for (const char* bad : {"abc", "5e9", "[1, 2]"}) {
    SCOPED_TRACE(bad);
    s = load(bad, &c);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("time_offset_s"), std::string::npos) << s.message();
  }
}

TEST(Hdf5Fallback, TruncatedFileAndUnknownLayoutSayWhy) {
  EventStream e;
  for (int i = 0; i < 50000; ++i)
    e.Append(static_cast<uint16_t>(i % 1280), static_cast<uint16_t>(i % 720), 1000LL * i, i & 1);
  const std::string whole = Dir("fallback") + "/seq_data.h5";
  ASSERT_TRUE(WriteLayoutH5Events(whole, {{M3edEventLayout(CameraSide::kLeft), &e}}, true).ok());
  std::ifstream in(whole, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  uint64_t eof = 0;
  ASSERT_TRUE(ReadHdf5EndOfFileAddress(whole, &eof).ok());
  EXPECT_EQ(eof, bytes.size());
  const std::string cut = Dir("fallback") + "/cut_data.h5";
  std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  std::unique_ptr<Sequence> seq;
  Status s = OpenSequence(cut, SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(cut + ": truncated HDF5 file: its superblock puts the end of the file at byte " +
                             std::to_string(bytes.size()) + ", but the file ends at byte " +
                             std::to_string(bytes.size() / 2)),
            std::string::npos)
      << s.message();
  // Readable, but of no known layout.
  H5EventLayout other;
  other.x = "cam/x";
  other.y = "cam/y";
  other.t = "cam/t";
  other.p = "cam/p";
  other.ms_to_idx = "";
  other.t_offset = "";
  const std::string unknown = Dir("fallback") + "/other.h5";
  ASSERT_TRUE(WriteLayoutH5Events(unknown, {{other, &e}}, false).ok());
  s = OpenSequence(unknown, SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(unknown + ": an HDF5 file of no known layout"), std::string::npos)
      << s.message();
  EXPECT_NE(s.message().find("top-level objects: cam"), std::string::npos) << s.message();
  // A damaged superblock names the byte.
  bytes[13] = 7;
  const std::string bad = Dir("fallback") + "/bad_data.h5";
  std::ofstream(bad, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  s = OpenSequence(bad, SequenceOpenOptions(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("size of offsets 7 at byte 13"), std::string::npos) << s.message();
}

TEST(M3ed, LayoutWriterRoundTrip) {
  EventStream l, r;
  std::mt19937 rng(9);
  for (int i = 0; i < 30000; ++i) {
    l.Append(static_cast<uint16_t>(rng() % 1280), static_cast<uint16_t>(rng() % 720), 1000LL * (5 + i / 3),
             rng() & 1);
    r.Append(static_cast<uint16_t>(rng() % 1280), static_cast<uint16_t>(rng() % 720), 1000LL * (7 + i / 2),
             rng() & 1);
  }
  const std::string path = Dir("m3ed_writer") + "/seq_data.h5";
  ASSERT_TRUE(
      WriteLayoutH5Events(
          path, {{M3edEventLayout(CameraSide::kLeft), &l}, {M3edEventLayout(CameraSide::kRight), &r}}, true)
          .ok());
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenSequence(path, SequenceOpenOptions(), &seq).ok());
  EXPECT_EQ(seq->format(), "m3ed");
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kRight, &src).ok());
  EventStream got;
  ASSERT_TRUE(src->ReadUntil(INT64_MAX, &got).ok());
  EXPECT_EQ(got.t_ns(), r.t_ns());
  EXPECT_EQ(got.y(), r.y());
}

TEST(Tumvie, LayoutWriterRefusesEpochStampsForItsMsIndex) {
  EventStream e;
  e.Append(1, 2, 1600000000LL * 1000000000LL, 1);  // 1.6e9 s: a ms index from 0 would need 1.6e12 entries
  H5EventLayout tumvie;
  tumvie.t_offset = "";
  const std::string path = Dir("tumvie_writer") + "/seq-events_left.h5";
  const Status s = WriteLayoutH5Events(path, {{tumvie, &e}}, false);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("ms_to_idx counts milliseconds from t = 0"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace evtrack
