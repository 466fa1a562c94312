#include "core/io/dvs_bag_export.h"

#include <algorithm>

#include "core/io/ros_msgs.h"
#include "core/io/rosbag_writer.h"
#include "core/time.h"

namespace evtrack {

namespace {

constexpr char kEventArrayMd5[] = "5e8beee5a6c107e504c2e78903c224b8";
constexpr char kCameraInfoMd5[] = "c9a58c1b0b154e0e6da7578cb991d214";
constexpr char kPoseStampedMd5[] = "d3812c3cbc69362b77dc0b19b345f8f5";

constexpr char kSep[] =
    "\n================================================================================\n";
const std::string kHeaderDef = "MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n";

std::string EventArrayDef() {
  return "Header header\nuint32 height\nuint32 width\nEvent[] events\n" + std::string(kSep) + kHeaderDef +
         kSep + "MSG: dvs_msgs/Event\nuint16 x\nuint16 y\ntime ts\nbool polarity\n";
}
std::string CameraInfoDef() {
  return "Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] D\nfloat64[9] K\n"
         "float64[9] R\nfloat64[12] P\nuint32 binning_x\nuint32 binning_y\nRegionOfInterest roi\n" +
         std::string(kSep) + kHeaderDef + kSep +
         "MSG: sensor_msgs/RegionOfInterest\nuint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\n"
         "bool do_rectify\n";
}
std::string PoseStampedDef() {
  return "Header header\nPose pose\n" + std::string(kSep) + kHeaderDef + kSep +
         "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n" + kSep +
         "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n" + kSep +
         "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n";
}

CameraInfoMsg CameraInfoOf(const StereoRig& rig, CameraSide side, int64_t stamp_ns) {
  const PinholeCamera& c = rig.raw(side);
  CameraInfoMsg m;
  m.header.stamp_ns = stamp_ns;
  m.header.frame_id = side == CameraSide::kLeft ? "davis_left" : "davis_right";
  m.width = static_cast<uint32_t>(c.width);
  m.height = static_cast<uint32_t>(c.height);
  m.distortion_model = c.distortion == DistortionModel::kEquidistant ? "equidistant" : "plumb_bob";
  m.D = c.coeffs;
  if (c.distortion == DistortionModel::kNone) m.D.assign(5, 0.0);
  m.K = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  const Eigen::Matrix3d& R = rig.R_rect(side);
  for (int i = 0; i < 9; ++i) m.R[i] = R(i / 3, i % 3);
  const PinholeCamera& r = rig.rectified;
  const double tx = side == CameraSide::kLeft ? 0.0 : -r.fx * rig.baseline_m;
  m.P = {r.fx, 0, r.cx, tx, 0, r.fy, r.cy, 0, 0, 0, 1, 0};
  return m;
}

}  // namespace

Status WriteDvsBag(const Sequence& src, const std::string& path, int64_t t0, int64_t t1,
                   const DvsBagExportOptions& o) {
  if (o.message_ns <= 0) return Status::Error("bag export: message_ns must be positive");
  t0 = std::max(t0, src.t_begin_ns());
  const bool to_end = t1 >= src.t_end_ns();
  t1 = std::min(t1, src.t_end_ns());
  if (t1 < t0)
    return Status::Error(src.path() + ": empty time slice [" + FormatSec9(t0) + ", " + FormatSec9(t1) + ")");
  if (t0 < 0)
    return Status::Error(src.path() + ": events start at " + FormatSec9(t0) +
                         " s, before the epoch: a ROS bag cannot hold negative times");
  BagWriter w;
  EVTRACK_RETURN_IF_ERROR(w.Open(path, o.compression));
  const StereoRig& rig = src.rig();
  const int sides = src.has_right() ? 2 : 1;
  const char* const topics[] = {"/davis/left/events", "/davis/right/events"};
  const char* const info_topics[] = {"/davis/left/camera_info", "/davis/right/camera_info"};
  uint32_t conn[2] = {0, 0};
  for (int s = 0; s < sides; ++s)
    conn[s] = w.AddConnection(topics[s], "dvs_msgs/EventArray", kEventArrayMd5, EventArrayDef());
  if (rig.Check().ok()) {
    std::vector<uint8_t> msg;
    for (int s = 0; s < sides; ++s) {
      const uint32_t c =
          w.AddConnection(info_topics[s], "sensor_msgs/CameraInfo", kCameraInfoMd5, CameraInfoDef());
      msg.clear();
      EncodeCameraInfo(CameraInfoOf(rig, static_cast<CameraSide>(s), t0), &msg);
      EVTRACK_RETURN_IF_ERROR(w.Write(c, t0, msg));
    }
  }
  // Events: both cameras interleaved by message window, so record times
  // never go back within a connection.
  std::unique_ptr<EventSource> in[2];
  for (int s = 0; s < sides; ++s) {
    EVTRACK_RETURN_IF_ERROR(src.OpenEvents(static_cast<CameraSide>(s), &in[s]));
    EventStream skip;
    for (int64_t t = src.t_begin_ns(); t < t0 && !in[s]->Done();) {
      t = std::min(t + kNsPerSec / 4, t0);
      skip.Clear();
      EVTRACK_RETURN_IF_ERROR(in[s]->ReadUntil(t, &skip));
    }
  }
  EventStream chunk;
  std::vector<uint8_t> msg;
  uint32_t seq[2] = {0, 0};
  for (int64_t t = t0;;) {
    int64_t next = t + o.message_ns;
    const bool last = to_end ? t > src.t_end_ns() : next >= t1;
    if (last) next = to_end ? INT64_MAX : t1;
    bool more = false;
    for (int s = 0; s < sides; ++s) {
      if (in[s]->Done()) continue;
      chunk.Clear();
      EVTRACK_RETURN_IF_ERROR(in[s]->ReadUntil(next, &chunk));
      if (!chunk.empty()) {
        RosHeader h;
        h.seq = seq[s]++;
        h.stamp_ns = std::max(t, chunk.t_front_ns());
        h.frame_id = s == 0 ? "davis_left" : "davis_right";
        msg.clear();
        EncodeEventArray(h, static_cast<uint32_t>(rig.raw(static_cast<CameraSide>(s)).width),
                         static_cast<uint32_t>(rig.raw(static_cast<CameraSide>(s)).height), chunk.All(),
                         &msg);
        EVTRACK_RETURN_IF_ERROR(w.Write(conn[s], h.stamp_ns, msg));
      }
      more = more || !in[s]->Done();
    }
    if (last || !more) break;
    t = next;
  }
  if (const Trajectory* gt = src.groundtruth()) {
    const uint32_t c =
        w.AddConnection("/groundtruth/pose", "geometry_msgs/PoseStamped", kPoseStampedMd5, PoseStampedDef());
    uint32_t k = 0;
    for (const StampedPose& p : gt->poses()) {
      if (p.t_ns < t0 || p.t_ns > t1 || p.t_ns < 0) continue;
      PoseMsg pm;
      pm.header.seq = k++;
      pm.header.stamp_ns = p.t_ns;
      pm.header.frame_id = "world";
      pm.position = p.T_world_cam.translation();
      pm.orientation = p.T_world_cam.quaternion();
      msg.clear();
      EncodePoseStamped(pm, &msg);
      EVTRACK_RETURN_IF_ERROR(w.Write(c, p.t_ns, msg));
    }
  }
  return w.Close();
}

}  // namespace evtrack
