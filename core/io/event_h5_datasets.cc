#include "core/io/event_h5_datasets.h"

#include <dirent.h>
#include <hdf5.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/io/h5_events.h"
#include "core/io/h5_filters.h"
#include "core/io/mvsec.h"
#include "core/io/path_util.h"
#include "core/io/tum.h"

namespace evtrack {

H5EventLayout M3edEventLayout(CameraSide side) {
  const std::string p = side == CameraSide::kLeft ? "prophesee/left/" : "prophesee/right/";
  H5EventLayout l;
  l.x = p + "x";
  l.y = p + "y";
  l.t = p + "t";
  l.p = p + "p";
  l.ms_to_idx = "";  // ms_map_idx: not needed for streaming (never trusted for seeks)
  l.t_offset = "";
  return l;
}

namespace {

class EventH5Sequence : public Sequence {
 public:
  std::string name() const override { return name_; }
  std::string format() const override { return format_; }
  std::string path() const override { return path_; }
  const StereoRig& rig() const override { return rig_; }
  bool has_right() const override { return !right_path_.empty() && rig_.has_right; }
  int64_t t_begin_ns() const override { return t0_; }
  int64_t t_end_ns() const override { return t1_; }
  const Trajectory* groundtruth() const override { return gt_.empty() ? nullptr : &gt_; }
  bool KnownEventCounts(CameraSide side, EventCounts* c) const override {
    if (side == CameraSide::kRight && !has_right()) {
      *c = EventCounts();
      return true;
    }
    return false;
  }
  Status OpenEvents(CameraSide side, std::unique_ptr<EventSource>* out) const override {
    if (side == CameraSide::kRight && !has_right())
      return Status::Error(path_ + ": no right camera (this sequence is monocular)");
    std::unique_ptr<H5EventReader> r;
    EVTRACK_RETURN_IF_ERROR(H5EventReader::Open(side == CameraSide::kLeft ? path_ : right_path_,
                                                layout_[static_cast<int>(side)], &r));
    *out = CheckPixels(std::move(r), rig_.raw(side).width, rig_.raw(side).height);
    return Status::Ok();
  }

  std::string format_, path_, right_path_, name_;
  H5EventLayout layout_[2];
  StereoRig rig_;
  Trajectory gt_;
  int64_t t0_ = 0, t1_ = 0;
};

// Time range of both cameras and the common part of the two openers.
Status Finish(EventH5Sequence* seq, const DatasetConfig& config, bool calibrated, int default_w,
              int default_h) {
  std::unique_ptr<H5EventReader> l;
  EVTRACK_RETURN_IF_ERROR(H5EventReader::Open(seq->path_, seq->layout_[0], &l));
  seq->t0_ = l->t_begin_ns();
  seq->t1_ = l->t_end_ns();
  if (!seq->right_path_.empty()) {
    std::unique_ptr<H5EventReader> r;
    EVTRACK_RETURN_IF_ERROR(H5EventReader::Open(seq->right_path_, seq->layout_[1], &r));
    if (r->size() > 0) {
      if (l->size() == 0) seq->t0_ = r->t_begin_ns(), seq->t1_ = r->t_end_ns();
      seq->t0_ = std::min(seq->t0_, r->t_begin_ns());
      seq->t1_ = std::max(seq->t1_, r->t_end_ns());
    }
  }
  if (!calibrated) {
    seq->rig_ = StereoRig();
    const int w = config.sensor_width > 0 ? config.sensor_width : default_w;
    const int h = config.sensor_height > 0 ? config.sensor_height : default_h;
    seq->rig_.left.width = seq->rig_.right.width = seq->rig_.rectified.width = w;
    seq->rig_.left.height = seq->rig_.right.height = seq->rig_.rectified.height = h;
    seq->name_ += " (uncalibrated)";
  }
  if (seq->right_path_.empty()) seq->rig_.has_right = false;
  if (!config.groundtruth_file.empty()) {
    EVTRACK_RETURN_IF_ERROR(ReadConfigGroundtruth(config, config.groundtruth_file, &seq->gt_));
    ApplyGroundtruthConfig(config, &seq->gt_);
  }
  return Status::Ok();
}

// The calibration the config gives (a .json file is TUM-VIE's).
Status CalibrationFromConfig(const DatasetConfig& config, StereoRig* rig, bool* found) {
  *found = false;
  if ((config.calibration_source == "auto" || config.calibration_source == "file") &&
      path::EndsWith(config.calibration_file, ".json")) {
    EVTRACK_RETURN_IF_ERROR(ReadTumvieCalibration(config.calibration_file, rig));
    *found = true;
    return Status::Ok();
  }
  return ConfigCalibration(config, rig, found);
}

std::string FindTumvieCalibration(const std::string& events_path) {
  for (const std::string& dir : {path::Dir(events_path), path::Dir(events_path) + "/.."}) {
    std::vector<std::string> found;
    if (DIR* d = opendir(dir.c_str())) {
      while (dirent* e = readdir(d)) {
        const std::string n = e->d_name;
        if (n.rfind("camera-calibration", 0) == 0 && path::EndsWith(n, ".json"))
          found.push_back(dir + "/" + n);
      }
      closedir(d);
    }
    if (found.size() == 1) return found[0];
  }
  return "";
}

// HDF5 numeric dataset -> doubles (any shape).
Status ReadDoubles(h5::Id file, const std::string& path, const std::string& name, std::vector<double>* v) {
  h5::Handle ds;
  EVTRACK_RETURN_IF_ERROR(h5::OpenDataset(file, path, name, &ds));
  h5::Handle space(H5Dget_space(ds.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n <= 0 || n > 64)
    return Status::Error(path + ": dataset '" + name + "' has " + std::to_string(n) + " values");
  v->resize(static_cast<size_t>(n));
  if (h5::Read(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, v->data()) < 0)
    return Status::Error(path + ": cannot read dataset '" + name + "' as numbers");
  return Status::Ok();
}

// A string dataset (fixed or variable length, as h5py writes them).
Status ReadString(h5::Id file, const std::string& path, const std::string& name, std::string* s) {
  h5::Handle ds;
  EVTRACK_RETURN_IF_ERROR(h5::OpenDataset(file, path, name, &ds));
  h5::Handle type(H5Dget_type(ds.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING)
    return Status::Error(path + ": dataset '" + name + "' is not a string");
  if (H5Tis_variable_str(type.get()) > 0) {
    h5::Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* p = nullptr;
    if (h5::Read(ds.get(), mem.get(), H5S_ALL, H5S_ALL, &p) < 0 || !p)
      return Status::Error(path + ": cannot read dataset '" + name + "'");
    *s = p;
    std::free(p);
  } else {
    const size_t n = H5Tget_size(type.get());
    if (n == 0 || n > 4096)
      return Status::Error(path + ": dataset '" + name + "' has a string of " + std::to_string(n) + " bytes");
    std::string buf(n, '\0');
    h5::Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), n);
    if (h5::Read(ds.get(), mem.get(), H5S_ALL, H5S_ALL, &buf[0]) < 0)
      return Status::Error(path + ": cannot read dataset '" + name + "'");
    *s = buf.substr(0, buf.find('\0'));
  }
  return Status::Ok();
}

Status SetDistortion(const std::string& model, const std::vector<double>& d, const std::string& where,
                     PinholeCamera* c) {
  if (!ParseDistortionModel(model, &c->distortion))
    return Status::Error(where + ": unknown distortion model '" + model + "' (radtan, equidistant)");
  c->coeffs = d;
  const Status s = c->Check();
  return s.ok() ? s : Status::Error(where + ": " + s.message());
}

}  // namespace

bool IsTumvieFile(const std::string& path) {
  return H5FileHasDataset(path, "events/t") && H5FileHasDataset(path, "events/x") &&
         !H5FileHasDataset(path, "t_offset") && !H5FileHasDataset(path, "davis/left/events");
}

bool IsM3edFile(const std::string& path) {
  return H5FileHasDataset(path, "prophesee/left/x") && H5FileHasDataset(path, "prophesee/left/t");
}

Status ReadTumvieCalibration(const std::string& path, StereoRig* rig) {
  std::ifstream f(path);
  if (!f) return Status::Error(path + ": cannot open file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    return Status::Error(path + ": not valid JSON (" + e.what() + ")");
  }
  try {
    const nlohmann::json& v = j.at("value0");
    StereoRig out;
    SE3 T_imu_cam[2];
    for (int s = 0; s < 2; ++s) {
      const int i = 2 + s;  // cameras 0, 1: frame cameras; 2, 3: event cameras
      const std::string where = path + ": key 'value0.intrinsics[" + std::to_string(i) + "]'";
      const nlohmann::json& in = v.at("intrinsics").at(i);
      const std::string type = in.at("camera_type").get<std::string>();
      if (type != "kb4")
        return Status::Error(where + ".camera_type: '" + type + "' is not supported (kb4 = equidistant)");
      const nlohmann::json& k = in.at("intrinsics");
      PinholeCamera& c = s == 0 ? out.left : out.right;
      c.fx = k.at("fx").get<double>();
      c.fy = k.at("fy").get<double>();
      c.cx = k.at("cx").get<double>();
      c.cy = k.at("cy").get<double>();
      const nlohmann::json& res = v.at("resolution").at(i);
      c.width = res.at(0).get<int>();
      c.height = res.at(1).get<int>();
      EVTRACK_RETURN_IF_ERROR(SetDistortion("equidistant",
                                            {k.at("k1").get<double>(), k.at("k2").get<double>(),
                                             k.at("k3").get<double>(), k.at("k4").get<double>()},
                                            where, &c));
      const nlohmann::json& T = v.at("T_imu_cam").at(i);
      const Eigen::Quaterniond q(T.at("qw").get<double>(), T.at("qx").get<double>(), T.at("qy").get<double>(),
                                 T.at("qz").get<double>());
      if (!(q.norm() > 0.5))
        return Status::Error(path + ": key 'value0.T_imu_cam[" + std::to_string(i) + "]': not a rotation");
      T_imu_cam[s] = SE3(
          q, Eigen::Vector3d(T.at("px").get<double>(), T.at("py").get<double>(), T.at("pz").get<double>()));
    }
    out.T_right_left = T_imu_cam[1].inverse() * T_imu_cam[0];
    const Status s = out.ComputeRectification();
    if (!s.ok()) return Status::Error(path + ": " + s.message());
    *rig = out;
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(path + ": missing or wrong key (" + std::string(e.what()) + ")");
  }
  return Status::Ok();
}

Status ReadM3edCalibration(const std::string& path, StereoRig* rig) {
  h5::Handle file;
  EVTRACK_RETURN_IF_ERROR(h5::OpenFileReadOnly(path, &file));
  StereoRig out;
  Eigen::Matrix4d T[2];
  for (int s = 0; s < 2; ++s) {
    const std::string g = std::string("prophesee/") + (s == 0 ? "left" : "right") + "/calib/";
    PinholeCamera& c = s == 0 ? out.left : out.right;
    std::vector<double> v;
    EVTRACK_RETURN_IF_ERROR(ReadDoubles(file.get(), path, g + "intrinsics", &v));
    if (v.size() != 4) return Status::Error(path + ": dataset '" + g + "intrinsics' must hold fx fy cx cy");
    c.fx = v[0], c.fy = v[1], c.cx = v[2], c.cy = v[3];
    EVTRACK_RETURN_IF_ERROR(ReadDoubles(file.get(), path, g + "resolution", &v));
    if (v.size() != 2) return Status::Error(path + ": dataset '" + g + "resolution' must hold width height");
    c.width = static_cast<int>(v[0]), c.height = static_cast<int>(v[1]);
    std::string model;
    EVTRACK_RETURN_IF_ERROR(ReadString(file.get(), path, g + "distortion_model", &model));
    EVTRACK_RETURN_IF_ERROR(ReadDoubles(file.get(), path, g + "distortion_coeffs", &v));
    EVTRACK_RETURN_IF_ERROR(SetDistortion(model, v, path + ": dataset '" + g + "distortion_model'", &c));
    EVTRACK_RETURN_IF_ERROR(ReadDoubles(file.get(), path, g + "T_to_prophesee_left", &v));
    if (v.size() != 16) return Status::Error(path + ": dataset '" + g + "T_to_prophesee_left' must be 4 x 4");
    for (int k = 0; k < 16; ++k) T[s](k / 4, k % 4) = v[k];
  }
  out.T_right_left = SE3::FromMatrix(T[1] * T[0].inverse());
  const Status st = out.ComputeRectification();
  if (!st.ok()) return Status::Error(path + ": " + st.message());
  *rig = out;
  return Status::Ok();
}

Status OpenTumvieSequence(const std::string& path, const DatasetConfig& config,
                          std::unique_ptr<Sequence>* out) {
  std::unique_ptr<EventH5Sequence> seq(new EventH5Sequence());
  seq->format_ = "tumvie";
  seq->path_ = path;
  seq->name_ = path::Base(path);
  const size_t at = path.rfind("left");
  if (at != std::string::npos) {
    const std::string right = path.substr(0, at) + "right" + path.substr(at + 4);
    if (path::IsRegularFile(right)) seq->right_path_ = right;
  }
  bool calibrated = false;
  EVTRACK_RETURN_IF_ERROR(CalibrationFromConfig(config, &seq->rig_, &calibrated));
  if (!calibrated && config.calibration_source != "none") {
    const std::string json = FindTumvieCalibration(path);
    if (!json.empty()) {
      EVTRACK_RETURN_IF_ERROR(ReadTumvieCalibration(json, &seq->rig_));
      calibrated = true;
    }
  }
  EVTRACK_RETURN_IF_ERROR(Finish(seq.get(), config, calibrated, 1280, 720));
  *out = std::move(seq);
  return Status::Ok();
}

Status OpenM3edSequence(const std::string& path, const DatasetConfig& config,
                        std::unique_ptr<Sequence>* out) {
  std::unique_ptr<EventH5Sequence> seq(new EventH5Sequence());
  seq->format_ = "m3ed";
  seq->path_ = path;
  seq->name_ = path::Base(path);
  seq->layout_[0] = M3edEventLayout(CameraSide::kLeft);
  seq->layout_[1] = M3edEventLayout(CameraSide::kRight);
  if (H5FileHasDataset(path, "prophesee/right/x")) seq->right_path_ = path;
  bool calibrated = false;
  EVTRACK_RETURN_IF_ERROR(CalibrationFromConfig(config, &seq->rig_, &calibrated));
  if (!calibrated && config.calibration_source != "none" &&
      H5FileHasDataset(path, "prophesee/left/calib/intrinsics") &&
      H5FileHasDataset(path, "prophesee/right/calib/intrinsics")) {
    EVTRACK_RETURN_IF_ERROR(ReadM3edCalibration(path, &seq->rig_));
    calibrated = true;
  }
  EVTRACK_RETURN_IF_ERROR(Finish(seq.get(), config, calibrated, 1280, 720));
  *out = std::move(seq);
  return Status::Ok();
}

namespace {
Status WriteColumn(hid_t file, const std::string& path, const std::string& name, hid_t file_type,
                   hid_t mem_type, const void* data, hsize_t n, bool lzf) {
  h5::Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_obj_track_times(dcpl.get(), false);
  const hsize_t chunk = std::max<hsize_t>(1, std::min<hsize_t>(n, 16384));
  H5Pset_chunk(dcpl.get(), 1, &chunk);
  const unsigned cd[3] = {4, 0, static_cast<unsigned>(chunk * H5Tget_size(file_type))};
  if (lzf && H5Pset_filter(dcpl.get(), kH5FilterLzf, H5Z_FLAG_OPTIONAL, 3, cd) < 0)
    return Status::Error(path + ": cannot set the LZF filter on '" + name + "'");
  const hsize_t dims = n;
  h5::Handle space(H5Screate_simple(1, &dims, nullptr), H5Sclose);
  h5::Handle ds(H5Dcreate2(file, name.c_str(), file_type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
                H5Dclose);
  if (!ds.valid() || (n > 0 && H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
    return Status::Error(path + ": cannot write dataset '" + name + "'");
  return Status::Ok();
}
}  // namespace

Status WriteLayoutH5Events(const std::string& path, const std::vector<H5LayoutCamera>& cameras, bool lzf) {
  if (lzf && !RegisterLzfFilter()) return Status::Error(path + ": the LZF filter is not available");
  h5::Handle file;
  EVTRACK_RETURN_IF_ERROR(h5::CreateFile(path, &file));
  for (const H5LayoutCamera& c : cameras) {
    const EventStream& e = *c.events;
    const hsize_t n = e.size();
    std::vector<int64_t> t_us(n);
    for (size_t i = 0; i < n; ++i) t_us[i] = e.t_ns()[i] / 1000;
    const H5EventLayout& l = c.layout;
    EVTRACK_RETURN_IF_ERROR(
        WriteColumn(file.get(), path, l.x, H5T_STD_U16LE, H5T_NATIVE_UINT16, e.x().data(), n, lzf));
    EVTRACK_RETURN_IF_ERROR(
        WriteColumn(file.get(), path, l.y, H5T_STD_U16LE, H5T_NATIVE_UINT16, e.y().data(), n, lzf));
    EVTRACK_RETURN_IF_ERROR(
        WriteColumn(file.get(), path, l.t, H5T_STD_I64LE, H5T_NATIVE_INT64, t_us.data(), n, lzf));
    EVTRACK_RETURN_IF_ERROR(
        WriteColumn(file.get(), path, l.p, H5T_STD_U8LE, H5T_NATIVE_UINT8, e.polarity().data(), n, lzf));
    if (!l.ms_to_idx.empty()) {
      // The index counts milliseconds from t = 0 (TUM-VIE's stamps start at
      // the sequence start): refuse epoch-scale stamps rather than allocate.
      constexpr int64_t kMaxIndexMs = int64_t{100} * 1000 * 1000;  // ~28 hours
      if (n > 0 && (t_us[0] < 0 || t_us[n - 1] / 1000 > kMaxIndexMs))
        return Status::Error(path + ": " + l.ms_to_idx +
                             " counts milliseconds from t = 0, but the events span " +
                             std::to_string(t_us[0]) + " .. " + std::to_string(t_us[n - 1]) +
                             " us; write stamps from the sequence start");
      std::vector<uint64_t> ms;
      for (size_t i = 0; i < n; ++i)
        while (static_cast<int64_t>(ms.size()) * 1000 <= t_us[i]) ms.push_back(i);
      ms.push_back(n);
      EVTRACK_RETURN_IF_ERROR(WriteColumn(file.get(), path, l.ms_to_idx, H5T_STD_U64LE, H5T_NATIVE_UINT64,
                                          ms.data(), ms.size(), false));
    }
  }
  return Status::Ok();
}

void RegisterEventH5DatasetFormats() {
  auto opener = [](Status (*open)(const std::string&, const DatasetConfig&, std::unique_ptr<Sequence>*)) {
    return [open](const std::string& path, const SequenceOpenOptions& opts, std::unique_ptr<Sequence>* out) {
      DatasetConfig config;
      EVTRACK_RETURN_IF_ERROR(LoadDatasetConfig(opts.dataset_config, &config));
      return open(path, config, out);
    };
  };
  RegisterSequenceFormat(
      "m3ed", [](const std::string& p) { return IsM3edFile(p); }, opener(&OpenM3edSequence));
  RegisterSequenceFormat(
      "tumvie", [](const std::string& p) { return IsTumvieFile(p); }, opener(&OpenTumvieSequence));
}

}  // namespace evtrack
