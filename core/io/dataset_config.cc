#include "core/io/dataset_config.h"

#include <cmath>
#include <utility>

#include "core/io/calib_readers.h"
#include "core/io/tum.h"
#include "core/time.h"
#include "core/trajectory.h"

namespace evtrack {

namespace {
std::string DirOf(const std::string& path) {
  const size_t s = path.rfind('/');
  return s == std::string::npos ? std::string() : path.substr(0, s + 1);
}
std::string Resolve(const std::string& base_file, const std::string& p) {
  if (p.empty() || p[0] == '/') return p;
  return DirOf(base_file) + p;
}
}  // namespace

void DatasetConfig::Read(YamlReader& r) {
  r.Get("name", &name);
  {
    YamlReader t = r.Child("topics");
    t.Get("left_events", &left_events_topic);
    t.Get("right_events", &right_events_topic);
    t.Get("left_camera_info", &left_camera_info_topic);
    t.Get("right_camera_info", &right_camera_info_topic);
    t.Get("groundtruth", &groundtruth_topic);
    t.Finish();
  }
  {
    YamlReader c = r.Child("calibration");
    c.Get("source", &calibration_source);
    c.Get("file", &calibration_file);
    calibration_file = Resolve(r.file(), calibration_file);
    c.Get("format", &calibration_format);
    c.Ignore("left");
    c.Ignore("right");
    const bool has_l = c.Has("left"), has_r = c.Has("right");
    if (has_l != has_r) c.Fail(has_l ? "right" : "left", "inline calibration needs both 'left' and 'right'");
    if (has_l) {
      RosCameraCalib lc, rc;
      Status s = ParseRosCameraYaml(c.node()["left"], r.file() + ": key 'calibration.left'", &lc);
      if (s.ok()) s = ParseRosCameraYaml(c.node()["right"], r.file() + ": key 'calibration.right'", &rc);
      if (s.ok()) s = RigFromRosCameras(lc, rc, r.file() + ": key 'calibration'", &inline_rig);
      if (!s.ok()) throw Error(s.message());
      has_inline_calibration = true;
    }
    c.Finish();
  }
  {
    YamlReader g = r.Child("groundtruth");
    g.Get("file", &groundtruth_file);
    groundtruth_file = Resolve(r.file(), groundtruth_file);
    if (g.Has("time_offset_s")) {
      std::string text;
      g.Get("time_offset_s", &text);
      if (!ParseSecToNs(text, &groundtruth_time_offset_ns))
        g.Fail("time_offset_s", "expected a number of seconds, got '" + text + "'");
    }
    std::string unit;
    g.Get("stamp_unit", &unit);
    if (!unit.empty()) {
      const std::pair<const char*, int64_t> units[] = {
          {"s", kNsPerSec}, {"ms", kNsPerMs}, {"us", kNsPerUs}, {"ns", 1}};
      bool known = false;
      for (const auto& u : units)
        if (unit == u.first) {
          groundtruth_ns_per_stamp_unit = u.second;
          known = true;
        }
      if (!known) g.Fail("stamp_unit", "expected s, ms, us or ns, got '" + unit + "'");
    }
    std::vector<double> T;
    g.Get("T_gt_leftcam", &T);
    if (!T.empty()) {
      if (T.size() != 16) g.Fail("T_gt_leftcam", "expected 16 numbers (row-major 4x4)");
      Eigen::Matrix4d M;
      for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = T[i];
      const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
      if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
        g.Fail("T_gt_leftcam", "the rotation part is not a rotation matrix");
      T_gt_leftcam = SE3(R, M.topRightCorner<3, 1>());
    }
    g.Finish();
  }
  {
    YamlReader s = r.Child("sensor");
    s.Get("width", &sensor_width);
    s.Get("height", &sensor_height);
    s.Finish();
  }
  {
    YamlReader d = r.Child("dsec");
    d.Get("right_events", &dsec_right_events);
    dsec_right_events = Resolve(r.file(), dsec_right_events);
    d.Finish();
  }
  r.Finish();
}

bool DatasetConfig::Check(std::string* why) const {
  const std::string s = calibration_source;
  if (s != "auto" && s != "inline" && s != "file" && s != "camera_info" && s != "none") {
    *why = "calibration.source must be auto, inline, file, camera_info or none, got '" + s + "'";
    return false;
  }
  if (s == "inline" && !has_inline_calibration) {
    *why = "calibration.source is inline but calibration.left/right are missing";
    return false;
  }
  if (s == "file" && calibration_file.empty()) {
    *why = "calibration.source is file but calibration.file is empty";
    return false;
  }
  const std::string f = calibration_format;
  if (!f.empty() && f != "esvo" && f != "kalibr" && f != "dsec" && f != "evtrack") {
    *why = "calibration.format must be esvo, kalibr, dsec or evtrack, got '" + f + "'";
    return false;
  }
  if (std::abs(groundtruth_time_offset_ns) > 4 * kNsPerSec * 1000000000LL) {
    *why = "groundtruth.time_offset_s must lie within +-4e9 s";
    return false;
  }
  if (sensor_width < 0 || sensor_height < 0 || sensor_width > 16384 || sensor_height > 16384) {
    *why = "sensor.width/height must be in 0..16384";
    return false;
  }
  return true;
}

Status LoadDatasetConfig(const std::string& path, DatasetConfig* out) {
  DatasetConfig c;
  if (!path.empty()) {
    try {
      YamlReader r = YamlReader::FromFile(path);
      c.Read(r);
      c.file = path;
      CheckOrThrow(c, path);
    } catch (const Error& e) {
      return Status::Error(e.what());
    }
  }
  *out = c;
  return Status::Ok();
}

Status ConfigCalibration(const DatasetConfig& c, StereoRig* rig, bool* found) {
  *found = false;
  const std::string& s = c.calibration_source;
  if ((s == "auto" || s == "inline") && c.has_inline_calibration) {
    *rig = c.inline_rig;
    *found = true;
    return Status::Ok();
  }
  if ((s == "auto" || s == "file") && !c.calibration_file.empty()) {
    EVTRACK_RETURN_IF_ERROR(ReadCalibrationFile(c.calibration_file, c.calibration_format, rig));
    *found = true;
  }
  return Status::Ok();
}

Status ReadConfigGroundtruth(const DatasetConfig& config, const std::string& path, Trajectory* traj) {
  return ReadTum(path, traj, /*allow_unsorted=*/true, config.groundtruth_ns_per_stamp_unit);
}

void ApplyGroundtruthConfig(const DatasetConfig& config, Trajectory* traj) {
  const int64_t dt = config.groundtruth_time_offset_ns;
  for (StampedPose& p : traj->mutable_poses()) {
    p.t_ns += dt;
    p.T_world_cam = p.T_world_cam * config.T_gt_leftcam;
  }
}

}  // namespace evtrack
