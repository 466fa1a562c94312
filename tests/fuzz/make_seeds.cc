// Writes the binary seed corpora of the fuzz harnesses (the text seeds are
// committed as written by hand): fuzz_make_seeds tests/fuzz/corpus
// Seeds are small valid inputs, like the test fixtures, so that the fuzzer
// starts from files the readers accept.
#include <hdf5.h>
#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/io/aedat4.h"
#include "core/io/event_h5_datasets.h"
#include "core/io/h5_depth.h"
#include "core/io/h5_events.h"
#include "core/io/h5_filters.h"
#include "core/io/prophesee_evt.h"
#include "core/io/ros_msgs.h"
#include "core/io/rosbag_writer.h"

namespace {

using namespace evtrack;

void Put(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) {
    std::fprintf(stderr, "%s: cannot write\n", path.c_str());
    std::exit(1);
  }
  std::fclose(f);
}

void Check(const Status& s) {
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    std::exit(1);
  }
}

EventStream SomeEvents(int n, int64_t t0_ns, int w, int h) {
  EventStream ev;
  for (int i = 0; i < n; ++i) ev.Append((i * 7) % w, (i * 5) % h, t0_ns + 1000 * (i / 2), i % 3 == 0);
  return ev;
}

void WriteDataset(hid_t file, const std::string& name, hid_t mem_type, hid_t file_type,
                  const std::vector<hsize_t>& dims, const void* data) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(dcpl, false);  // byte-identical seeds when regenerated
  hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t ds = H5Dcreate2(file, name.c_str(), file_type, space, lcpl, dcpl, H5P_DEFAULT);
  H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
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
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(dcpl, false);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t ds = H5Dcreate2(file, name.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT);
  H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.data());
  H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Tclose(type);
  H5Pclose(lcpl);
}

std::vector<uint8_t> Get(const std::string& path) {
  std::vector<uint8_t> bytes;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    uint8_t buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
    std::fclose(f);
  }
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds CORPUS_DIR\n");
    return 2;
  }
  const std::string out = argv[1];
  auto dir = [&](const std::string& name) {
    const std::string d = out + "/" + name;
    mkdir(out.c_str(), 0755);
    mkdir(d.c_str(), 0755);
    return d + "/";
  };
  const EventStream ev = SomeEvents(24, 1000000000LL, 346, 260);
  RosHeader hdr{7, 1000000000LL, "cam0"};

  std::vector<uint8_t> array, info, pose, odom, packet, evt3;
  EncodeEventArray(hdr, 346, 260, ev.All(), &array);
  Put(dir("msg_event_array") + "seed_1", array);
  CameraInfoMsg ci;
  ci.header = hdr;
  ci.width = 346;
  ci.height = 260;
  ci.distortion_model = "plumb_bob";
  ci.D = {-0.3, 0.1, 0.001, 0.002, 0.0};
  ci.K = {200, 0, 173, 0, 200, 130, 0, 0, 1};
  ci.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  ci.P = {200, 0, 173, 0, 0, 200, 130, 0, 0, 0, 1, 0};
  EncodeCameraInfo(ci, &info);
  Put(dir("msg_camera_info") + "seed_1", info);
  PoseMsg pm;
  pm.header = hdr;
  pm.child_frame_id = "body";
  pm.position = Eigen::Vector3d(1, 2, 3);
  EncodePoseStamped(pm, &pose);
  Put(dir("msg_pose_stamped") + "seed_1", pose);
  EncodeOdometry(pm, &odom);
  Put(dir("msg_odometry") + "seed_1", odom);
  EncodeEvt3(ev.All(), 1000000000LL - 5000, &evt3);
  Put(dir("msg_evt3") + "seed_1", evt3);
  EventPacketMsg pk;
  pk.header = hdr;
  pk.width = 640;
  pk.height = 480;
  pk.encoding = "evt3";
  EncodeEventPacket(pk, evt3, &packet);
  Put(dir("msg_event_packet") + "seed_1", packet);

  for (const char* comp : {"none", "lz4", "bz2"}) {
    BagWriter w;
    const std::string path = dir("bag") + "seed_" + comp + ".bag";
    Check(w.Open(path, comp, 4096));
    const uint32_t c_ev = w.AddConnection("/davis/left/events", "dvs_msgs/EventArray");
    const uint32_t c_ci = w.AddConnection("/davis/left/camera_info", "sensor_msgs/CameraInfo");
    const uint32_t c_pk = w.AddConnection("/davis/right/events", "event_camera_msgs/EventPacket");
    const uint32_t c_po = w.AddConnection("/optitrack/davis", "geometry_msgs/PoseStamped");
    Check(w.Write(c_ci, 1000000000LL, info));
    Check(w.Write(c_ev, 1000001000LL, array));
    Check(w.Write(c_pk, 1000002000LL, packet));
    Check(w.Write(c_po, 1000003000LL, pose));
    Check(w.Close());
  }

  Check(WriteH5Events(dir("h5_events") + "seed_1.h5", SomeEvents(40, 5000000000LL, 640, 480)));
  Check(WriteH5Events(dir("h5_events") + "seed_empty.h5", EventStream()));
  {
    H5DepthWriter w;
    Check(w.Open(dir("h5_depth") + "seed_1.h5", 4, 3));
    std::vector<float> d(12, 1.5f);
    d[5] = 0;
    Check(w.Append(1000000000LL, d.data()));
    Check(w.Append(1050000000LL, d.data()));
    Check(w.Close());
  }
  {
    std::vector<double> rows;
    for (int i = 0; i < 30; ++i)
      rows.insert(rows.end(),
                  {double(i % 346), double(i % 260), 1506117000.0 + 1e-5 * i, i % 2 ? 1.0 : -1.0});
    const std::string path = dir("mvsec") + "seed_1_data.hdf5";
    hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    WriteDataset(f, "davis/left/events", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {rows.size() / 4, 4},
                 rows.data());
    WriteDataset(f, "davis/right/events", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {rows.size() / 4, 4},
                 rows.data());
    H5Fclose(f);
  }
  {
    const EventStream raw_ev = SomeEvents(40, 1000, 640, 480);
    auto raw = [&](const std::string& name, const std::string& header, const std::vector<uint8_t>& words) {
      std::vector<uint8_t> bytes(header.begin(), header.end());
      bytes.insert(bytes.end(), words.begin(), words.end());
      Put(dir("prophesee_raw") + name, bytes);
    };
    std::vector<uint8_t> w2, w21, w3;
    EncodeEvt2(raw_ev.All(), &w2);
    EncodeEvt21(raw_ev.All(), false, &w21);
    EncodeEvt3(raw_ev.All(), 0, &w3);
    raw("seed_evt2.raw", "% date 2024-01-01\n% format EVT2;height=480;width=640\n% end\n", w2);
    raw("seed_evt21.raw", "% format EVT21;height=480;width=640\n% end\n", w21);
    raw("seed_evt3.raw", "% plugin_name hal_plugin_imx636\n% evt 3.0\n% end\n", w3);
  }
  {
    // AEDAT 4.0: a stereo file per compression (none, LZ4, zstd), and the
    // first packet body of each (the compression code, then the body as
    // stored) for the packet harness.
    const EventStream l = SomeEvents(30, 1700000000000000000LL, 346, 260);
    const EventStream r = SomeEvents(20, 1700000000000500000LL, 346, 260);
    for (int comp : {0, 1, 3}) {
      const std::string path = dir("aedat4") + "seed_c" + std::to_string(comp) + ".aedat4";
      Check(WriteAedat4Events(path, comp, l, &r, 346, 260, 8));
      Aedat4Header h;
      Check(ReadAedat4Header(path, &h));
      const std::vector<uint8_t> bytes = Get(path);
      const uint64_t at = h.streams.at(0).first_packet_offset;
      uint32_t n = 0;
      std::memcpy(&n, bytes.data() + at + 4, 4);
      std::vector<uint8_t> body = {static_cast<uint8_t>(comp)};
      body.insert(body.end(), bytes.begin() + at + 8, bytes.begin() + at + 8 + n);
      Put(dir("aedat4_packet") + "seed_c" + std::to_string(comp), body);
    }
  }
  {
    // TUM-VIE: events/{x,y,t,p} + ms_to_idx, no t_offset.
    const EventStream e = SomeEvents(40, 3000000, 1280, 720);
    Check(WriteLayoutH5Events(dir("tumvie") + "seed_1.h5", {{H5EventLayout(), &e}}, false));
  }
  {
    // M3ED: both cameras LZF-compressed, the calibration in the file.
    const std::string path = dir("m3ed") + "seed_1.h5";
    const EventStream l = SomeEvents(40, 2000000, 1280, 720), r = SomeEvents(30, 2500000, 1280, 720);
    Check(WriteLayoutH5Events(
        path, {{M3edEventLayout(CameraSide::kLeft), &l}, {M3edEventLayout(CameraSide::kRight), &r}}, true));
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    for (int s = 0; s < 2; ++s) {
      const std::string g = std::string("prophesee/") + (s == 0 ? "left" : "right") + "/calib/";
      const double intr[4] = {1030.0 + s, 1031.0 + s, 640.5, 360.5};
      const double res[2] = {1280, 720};
      const double dist[4] = {-0.05, 0.08, 0.0003 * s, -0.0002};
      double T[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
      if (s == 1) T[3] = -0.12;
      WriteDataset(f, g + "intrinsics", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {4}, intr);
      WriteDataset(f, g + "resolution", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {2}, res);
      WriteDataset(f, g + "distortion_coeffs", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {4}, dist);
      WriteDataset(f, g + "T_to_prophesee_left", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {16}, T);
      WriteString(f, g + "distortion_model", "radtan");
    }
    H5Fclose(f);
  }
  {
    // LZF chunks: the declared chunk size (2 bytes, little-endian), then the
    // compressed bytes; one with the size unknown (0).
    std::string text;
    for (int i = 0; i < 600; ++i) text += static_cast<char>("event camera "[i % 13] + (i % 50 == 0));
    std::string packed;
    Check(LzfFilterForTest(false, reinterpret_cast<const uint8_t*>(text.data()), text.size(), 0, &packed));
    for (unsigned chunk : {static_cast<unsigned>(text.size()), 0u}) {
      std::vector<uint8_t> bytes = {static_cast<uint8_t>(chunk & 0xff), static_cast<uint8_t>(chunk >> 8)};
      bytes.insert(bytes.end(), packed.begin(), packed.end());
      Put(dir("h5_lzf") + "seed_" + std::to_string(chunk), bytes);
    }
  }
  std::printf("seeds written under %s\n", out.c_str());
  return 0;
}
