// MVSEC and DSEC HDF5 sequences, from files the tests write with the HDF5 C
// API: exact events, ground truth, depth (NaN -> 0), Blosc-compressed DSEC
// events (filter 32001 through the Debian plugin), cam_to_cam.yaml, and
// damaged files (missing datasets, wrong shapes, truncation, bad values).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <vector>

#include "core/io/dsec.h"
#include "core/io/mvsec.h"
#include "core/time.h"

namespace evtrack {
namespace {

std::string TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + info->test_suite_name() + "_" + info->name() + "_" + name;
}

// Writes dataset `name` (creating intermediate groups) with the given dims.
void WriteDataset(hid_t file, const std::string& name, hid_t mem_type, hid_t file_type,
                  const std::vector<hsize_t>& dims, const void* data, hid_t dcpl = H5P_DEFAULT) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t space = dims.empty() ? H5Screate(H5S_SCALAR)
                             : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t ds = H5Dcreate2(file, name.c_str(), file_type, space, lcpl, dcpl, H5P_DEFAULT);
  ASSERT_GE(ds, 0) << name;
  ASSERT_GE(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0) << name;
  ASSERT_GE(H5Dclose(ds), 0) << name << " (filter failed when flushing chunks?)";
  H5Sclose(space);
  H5Pclose(lcpl);
}

struct MvsecFixture {
  std::vector<double> left, right;  // N x 4
  std::vector<double> pose_ts;
  std::vector<double> poses;  // M x 16
  std::vector<float> depth;   // K x 260 x 346
  std::vector<double> depth_ts;
};

MvsecFixture WriteMvsec(const std::string& data_path, bool with_right = true, int cols = 4) {
  MvsecFixture fx;
  std::mt19937 rng(4);
  double t = 1506117000.0;
  for (int i = 0; i < 1000; ++i) {
    t += 1e-6 * (1 + rng() % 300);
    fx.left.insert(fx.left.end(), {double(rng() % 346), double(rng() % 260), t, (rng() & 1) ? 1.0 : -1.0});
    if (cols == 5) fx.left.push_back(0);
  }
  t = 1506117000.0;
  for (int i = 0; i < 700; ++i) {
    t += 1e-6 * (1 + rng() % 400);
    fx.right.insert(fx.right.end(), {double(rng() % 346), double(rng() % 260), t, (rng() & 1) ? 1.0 : -1.0});
  }
  hid_t f = H5Fcreate(data_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  WriteDataset(f, "davis/left/events", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE,
               {fx.left.size() / cols, hsize_t(cols)}, fx.left.data());
  if (with_right)
    WriteDataset(f, "davis/right/events", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {fx.right.size() / 4, 4},
                 fx.right.data());
  H5Fclose(f);
  // Ground truth file.
  for (int i = 0; i < 5; ++i) {
    fx.pose_ts.push_back(1506117000.0 + 0.05 * i + 1e-7);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(0, 0, 1)).toRotationMatrix();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        fx.poses.push_back(r < 3 && c < 3 ? R(r, c) : (r == 3 ? (c == 3 ? 1.0 : 0.0) : 0.5 * i + r));
  }
  fx.poses[3 * 16 + 0] = NAN;  // a missing pose, as MVSEC marks them
  for (int k = 0; k < 2; ++k) {
    fx.depth_ts.push_back(1506117000.0 + 0.1 * k);
    for (int i = 0; i < 260 * 346; ++i) fx.depth.push_back(i % 7 == 0 ? NAN : 1.0f + 0.001f * (i % 1000) + k);
  }
  hid_t g = H5Fcreate(MvsecGroundTruthPath(data_path).c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  WriteDataset(g, "davis/left/pose", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {5, 4, 4}, fx.poses.data());
  WriteDataset(g, "davis/left/pose_ts", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {5}, fx.pose_ts.data());
  WriteDataset(g, "davis/left/depth_image_rect", H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, {2, 260, 346},
               fx.depth.data());
  WriteDataset(g, "davis/left/depth_image_rect_ts", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {2},
               fx.depth_ts.data());
  H5Fclose(g);
  return fx;
}

EventStream ReadAll(const Sequence& seq, CameraSide side, Status* st) {
  std::unique_ptr<EventSource> src;
  EventStream out;
  *st = seq.OpenEvents(side, &src);
  if (!st->ok()) return out;
  for (int64_t t = seq.t_begin_ns(); !src->Done(); t += 20 * kNsPerMs) {
    *st = src->ReadUntil(t, &out);
    if (!st->ok()) return out;
    if (t > seq.t_end_ns() + kNsPerSec) break;
  }
  return out;
}

TEST(H5Mvsec, EventsGroundTruthAndDepth) {
  const std::string path = TempPath("indoor_flying1_data.hdf5");
  const MvsecFixture fx = WriteMvsec(path);
  EXPECT_TRUE(IsMvsecFile(path));
  EXPECT_FALSE(IsDsecFile(path));
  std::unique_ptr<Sequence> seq;
  Status s = OpenMvsecSequence(path, DatasetConfig(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->format(), "mvsec");
  EXPECT_TRUE(seq->has_right());
  EXPECT_EQ(seq->t_begin_ns(), SecToNs(fx.left[2]));
  EXPECT_EQ(seq->t_end_ns(), SecToNs(fx.left[fx.left.size() - 2]));
  const EventStream left = ReadAll(*seq, CameraSide::kLeft, &s);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(left.size(), 1000u);
  for (size_t i = 0; i < left.size(); ++i) {
    ASSERT_EQ(left[i].x, fx.left[4 * i]);
    ASSERT_EQ(left[i].y, fx.left[4 * i + 1]);
    ASSERT_EQ(left[i].t_ns, SecToNs(fx.left[4 * i + 2])) << i;
    ASSERT_EQ(left[i].polarity, fx.left[4 * i + 3] > 0 ? 1 : 0);
  }
  EXPECT_EQ(ReadAll(*seq, CameraSide::kRight, &s).size(), 700u);
  // Ground truth: 4 valid poses (one NaN row skipped).
  ASSERT_NE(seq->groundtruth(), nullptr);
  const Trajectory& gt = *seq->groundtruth();
  ASSERT_EQ(gt.size(), 4u);
  EXPECT_EQ(gt[3].t_ns, SecToNs(fx.pose_ts[4]));
  EXPECT_NEAR((gt[3].T_world_cam.translation() - Eigen::Vector3d(2.0, 3.0, 4.0)).norm(), 0, 1e-12);
  EXPECT_NEAR(RotationAngle(gt[3].T_world_cam.rotation()), 0.4, 1e-12);
  // Depth.
  ASSERT_TRUE(seq->has_depth());
  std::unique_ptr<DepthSource> depth;
  ASSERT_TRUE(seq->OpenDepth(&depth).ok());
  ASSERT_EQ(depth->size(), 2u);
  EXPECT_EQ(depth->t_ns(1), SecToNs(fx.depth_ts[1]));
  std::vector<float> d;
  ASSERT_TRUE(depth->Read(1, &d).ok());
  ASSERT_EQ(d.size(), 260u * 346u);
  EXPECT_EQ(d[0], 0.0f);  // NaN -> 0
  EXPECT_EQ(d[1], fx.depth[260 * 346 + 1]);
  EXPECT_EQ(d[12345], fx.depth[260 * 346 + 12345]);
}

TEST(H5Mvsec, DamagedFilesNameFileAndDataset) {
  const std::string path = TempPath("x_data.hdf5");
  // Wrong shape: 5 columns.
  WriteMvsec(path, true, 5);
  std::unique_ptr<Sequence> seq;
  Status s = OpenMvsecSequence(path, DatasetConfig(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path + ": dataset 'davis/left/events' has 5 columns"), std::string::npos)
      << s.message();
  // Monocular file: the right camera says so.
  WriteMvsec(path, false);
  ASSERT_TRUE(OpenMvsecSequence(path, DatasetConfig(), &seq).ok());
  EXPECT_FALSE(seq->has_right());
  std::unique_ptr<EventSource> src;
  s = seq->OpenEvents(CameraSide::kRight, &src);
  EXPECT_NE(s.message().find("'davis/right/events' is missing"), std::string::npos) << s.message();
  // An HDF5 file without the expected datasets.
  const std::string other = TempPath("other.h5");
  hid_t f = H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const double v = 1;
  WriteDataset(f, "davis/left/image_raw", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {1}, &v);
  H5Fclose(f);
  EXPECT_FALSE(IsMvsecFile(other));
  s = OpenMvsecSequence(other, DatasetConfig(), &seq);
  EXPECT_NE(s.message().find(other + ": dataset 'davis/left/events' is missing"), std::string::npos)
      << s.message();
  // Bad polarity and pixel values name the row.
  MvsecFixture fx = WriteMvsec(path);
  fx.left[4 * 10 + 3] = 0.5;
  f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t ds = H5Dopen2(f, "davis/left/events", H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, fx.left.data());
  H5Dclose(ds);
  H5Fclose(f);
  ASSERT_TRUE(OpenMvsecSequence(path, DatasetConfig(), &seq).ok());
  ReadAll(*seq, CameraSide::kLeft, &s);
  EXPECT_NE(s.message().find(path + ": dataset 'davis/left/events', row 10: polarity"), std::string::npos)
      << s.message();
  // Truncated file.
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  s = OpenMvsecSequence(path, DatasetConfig(), &seq);
  if (s.ok()) ReadAll(*seq, CameraSide::kLeft, &s);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind(path, 0), 0u) << s.message();
}

// DSEC layout with Blosc compression (filter 32001: level 5, shuffle, blosclz).
void WriteDsecBlosc(const std::string& path, const EventStream& ev, int64_t t_offset_us) {
  ASSERT_TRUE(EnsureBloscPlugin())
      << "the Blosc HDF5 plugin (hdf5-filter-plugin-blosc-serial) is not available";
  const hsize_t n = ev.size();
  std::vector<uint32_t> t(n);
  for (size_t i = 0; i < n; ++i) t[i] = static_cast<uint32_t>(ev.t_ns()[i] / 1000 - t_offset_us);
  std::vector<uint64_t> ms;
  for (uint64_t k = 0, i = 0; k <= t.back() / 1000 + 1; ++k) {
    while (i < n && t[i] < 1000 * k) ++i;
    ms.push_back(i);
  }
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  const hsize_t chunk = std::min<hsize_t>(1024, n);
  H5Pset_chunk(dcpl, 1, &chunk);
  const unsigned cd[7] = {0, 0, 0, 0, 5, 1, 0};
  ASSERT_GE(H5Pset_filter(dcpl, 32001, H5Z_FLAG_OPTIONAL, 7, cd), 0);  // as h5py writes it
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  WriteDataset(f, "events/x", H5T_NATIVE_UINT16, H5T_STD_U16LE, {n}, ev.x().data(), dcpl);
  WriteDataset(f, "events/y", H5T_NATIVE_UINT16, H5T_STD_U16LE, {n}, ev.y().data(), dcpl);
  WriteDataset(f, "events/t", H5T_NATIVE_UINT32, H5T_STD_U32LE, {n}, t.data(), dcpl);
  WriteDataset(f, "events/p", H5T_NATIVE_UINT8, H5T_STD_U8LE, {n}, ev.polarity().data(), dcpl);
  WriteDataset(f, "t_offset", H5T_NATIVE_INT64, H5T_STD_I64LE, {}, &t_offset_us);
  WriteDataset(f, "ms_to_idx", H5T_NATIVE_UINT64, H5T_STD_U64LE, {ms.size()}, ms.data());
  H5Fclose(f);
  H5Pclose(dcpl);
}

bool DatasetUsesFilter(const std::string& path, const char* name, H5Z_filter_t id) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
  hid_t pl = H5Dget_create_plist(ds);
  bool found = false;
  for (int i = 0; i < H5Pget_nfilters(pl); ++i) {
    unsigned flags;
    size_t nelem = 0;
    char nm[64];
    unsigned fc;
    if (H5Pget_filter2(pl, i, &flags, &nelem, nullptr, sizeof(nm), nm, &fc) == id) found = true;
  }
  H5Pclose(pl);
  H5Dclose(ds);
  H5Fclose(f);
  return found;
}

TEST(H5Dsec, BloscCompressedStereoWithCamToCam) {
  const std::string root = TempPath("zurich_city_04_a");
  ::mkdir(root.c_str(), 0755);
  ::mkdir((root + "/events").c_str(), 0755);
  ::mkdir((root + "/events/left").c_str(), 0755);
  ::mkdir((root + "/events/right").c_str(), 0755);
  ::mkdir((root + "/calibration").c_str(), 0755);
  std::mt19937 rng(8);
  EventStream l, r;
  const int64_t t_off_us = 49599300523LL;
  // Structured (compressible) values, so that the chunks really go through
  // Blosc (an optional filter stores incompressible chunks raw).
  for (int i = 0; i < 3000; ++i)
    l.Append((i / 4 + rng() % 2) % 640, (i * 13) % 480, (t_off_us + 3 * i + 1) * 1000, (i / 3) & 1);
  for (int i = 0; i < 2000; ++i)
    r.Append((i / 3 + rng() % 2) % 640, (i * 7) % 480, (t_off_us + 4 * i + 2) * 1000, (i / 5) & 1);
  const std::string lp = root + "/events/left/events.h5", rp = root + "/events/right/events.h5";
  WriteDsecBlosc(lp, l, t_off_us);
  WriteDsecBlosc(rp, r, t_off_us);
  ASSERT_TRUE(DatasetUsesFilter(lp, "events/x", 32001));
  {  // ... and the chunks really are compressed (stored smaller than raw).
    hid_t f = H5Fopen(lp.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t ds = H5Dopen2(f, "events/t", H5P_DEFAULT);
    EXPECT_LT(H5Dget_storage_size(ds), 3000u * 4u / 2u);
    H5Dclose(ds);
    H5Fclose(f);
  }
  std::ofstream(root + "/calibration/cam_to_cam.yaml")
      << "intrinsics:\n"
         "  cam0: {camera_matrix: [553.469, 553.399, 346.653, 216.521], distortion_coeffs: [-0.0935648, "
         "0.194458, "
         "7.64243e-05, 0.00195639], distortion_model: plumb_bob, resolution: [640, 480]}\n"
         "  cam3: {camera_matrix: [552.182, 551.445, 314.136, 240.665], distortion_coeffs: [-0.0949, 0.2010, "
         "0.0002, "
         "0.0001], distortion_model: plumb_bob, resolution: [640, 480]}\n"
         "  camRect0: {camera_matrix: [534.094, 534.094, 335.446, 223.233], resolution: [640, 480]}\n"
         "extrinsics:\n"
         "  T_10: [[1, 0, 0, -0.05], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"
         "  T_21: [[1, 0, 0, -0.5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"
         "  T_32: [[1, 0, 0, -0.05], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"
         "  R_rect0: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n"
         "  R_rect3: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n";
  EXPECT_TRUE(IsDsecFile(lp));
  EXPECT_FALSE(IsMvsecFile(lp));
  std::unique_ptr<Sequence> seq;
  Status s = OpenDsecSequence(lp, DatasetConfig(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->format(), "dsec");
  EXPECT_TRUE(seq->has_right());
  EXPECT_NEAR(seq->rig().baseline_m, 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(seq->rig().rectified.fx, 534.094);
  EXPECT_EQ(seq->rig().left.distortion, DistortionModel::kRadTan);
  EXPECT_EQ(seq->t_begin_ns(), l.t_ns().front());
  const EventStream lr = ReadAll(*seq, CameraSide::kLeft, &s);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(lr.size(), l.size());
  for (size_t i = 0; i < l.size(); ++i) {
    ASSERT_EQ(lr[i].t_ns, l[i].t_ns);
    ASSERT_EQ(lr[i].x, l[i].x) << i;
    ASSERT_EQ(lr[i].y, l[i].y);
    ASSERT_EQ(lr[i].polarity, l[i].polarity);
  }
  EXPECT_EQ(ReadAll(*seq, CameraSide::kRight, &s).size(), r.size());

  // A pixel outside the 640 x 480 sensor is an error naming the file and the index.
  EventStream bad = l;
  bad.Truncate(100);
  bad.Append(700, 5, bad.t_back_ns() + 1000, 1);
  WriteDsecBlosc(lp, bad, t_off_us);
  ASSERT_TRUE(OpenDsecSequence(lp, DatasetConfig(), &seq).ok());
  const EventStream got = ReadAll(*seq, CameraSide::kLeft, &s);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(lp + ": events/x,y index 100: (x 700, y 5) is outside the 640 x 480 sensor"),
            std::string::npos)
      << s.message();
}

TEST(H5Dsec, MissingDatasetsAndMonocular) {
  const std::string dir = TempPath("mono");
  ::mkdir(dir.c_str(), 0755);
  const std::string p = dir + "/events.h5";
  hid_t f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const uint16_t x[2] = {1, 2};
  WriteDataset(f, "events/x", H5T_NATIVE_UINT16, H5T_STD_U16LE, {2}, x);
  WriteDataset(f, "events/t", H5T_NATIVE_UINT16, H5T_STD_U16LE, {2}, x);
  H5Fclose(f);
  std::unique_ptr<Sequence> seq;
  Status s = OpenDsecSequence(p, DatasetConfig(), &seq);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind(p + ":", 0), 0u) << s.message();
  EXPECT_NE(s.message().find("missing"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace evtrack
