#include "core/io/mvsec.h"

#include <hdf5.h>
#include <sys/stat.h>

#include <cmath>
#include <cstring>

#include "core/io/h5_events.h"
#include "core/io/h5_filters.h"
#include "core/io/tum.h"
#include "core/time.h"

namespace evtrack {

namespace {

constexpr hsize_t kSliceRows = 65536;
constexpr double kMaxAbsSec = 9e9;  // |t| beyond this does not fit int64 ns

bool IsFile(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// Reads rows [r0, r0 + n) of a rank-k float dataset whose rows hold
// `row_elems` values, converted to double.
Status ReadRows(hid_t ds, hsize_t r0, hsize_t n, const std::vector<uint64_t>& dims, double* buf,
                const std::string& file, const std::string& name) {
  h5::Handle fspace(H5Dget_space(ds), H5Sclose);
  std::vector<hsize_t> start(dims.size(), 0), count(dims.begin(), dims.end());
  start[0] = r0;
  count[0] = n;
  if (H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0)
    return Status::Error(file + ": dataset '" + name + "': bad row range " + std::to_string(r0));
  hsize_t total = 1;
  for (hsize_t c : count) total *= c;
  h5::Handle mspace(H5Screate_simple(1, &total, nullptr), H5Sclose);
  if (h5::Read(ds, H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), buf) < 0)
    return Status::Error(file + ": dataset '" + name + "': read failed at row " + std::to_string(r0) +
                         " (truncated or damaged file?)");
  return Status::Ok();
}

Status OpenFloatDataset(hid_t file, const std::string& path, const std::string& name, int rank,
                        h5::Handle* ds, std::vector<uint64_t>* dims) {
  EVTRACK_RETURN_IF_ERROR(h5::OpenDataset(file, path, name, ds));
  EVTRACK_RETURN_IF_ERROR(h5::CheckDataset(ds->get(), path, name, /*want_float=*/true, rank, dims));
  return h5::CheckStored(ds->get(), path, name);
}

// For datasets read whole (stamps, poses): as OpenFloatDataset, and bounded.
Status OpenLoadableFloatDataset(hid_t file, const std::string& path, const std::string& name, int rank,
                                h5::Handle* ds, std::vector<uint64_t>* dims) {
  EVTRACK_RETURN_IF_ERROR(OpenFloatDataset(file, path, name, rank, ds, dims));
  uint64_t n = 1;
  for (uint64_t d : *dims) n = d != 0 && n > (uint64_t{1} << 40) / d ? (uint64_t{1} << 40) : n * d;
  return h5::CheckLoadable(ds->get(), path, name, n, 8);
}

class MvsecEventSource : public EventSource {
 public:
  static Status Open(const std::string& path, const std::string& name, int width, int height,
                     std::unique_ptr<MvsecEventSource>* out) {
    std::unique_ptr<MvsecEventSource> s(new MvsecEventSource());
    s->path_ = path;
    s->name_ = name;
    s->width_ = width;
    s->height_ = height;
    EVTRACK_RETURN_IF_ERROR(h5::OpenFileReadOnly(path, &s->file_));
    std::vector<uint64_t> dims;
    EVTRACK_RETURN_IF_ERROR(OpenFloatDataset(s->file_.get(), path, name, 2, &s->ds_, &dims));
    if (dims[1] != 4)
      return Status::Error(path + ": dataset '" + name + "' has " + std::to_string(dims[1]) +
                           " columns, expected 4 (x, y, t, p)");
    s->dims_ = dims;
    s->n_ = dims[0];
    *out = std::move(s);
    return Status::Ok();
  }

  // Stamp (ns) of row i.
  Status TimeOfRow(hsize_t i, int64_t* t_ns) {
    double row[4];
    EVTRACK_RETURN_IF_ERROR(ReadRows(ds_.get(), i, 1, dims_, row, path_, name_));
    return StampOf(i, row[2], t_ns);
  }
  uint64_t size() const { return n_; }

  Status PeekNextTime(bool* has, int64_t* t_ns) override {
    if (buf_pos_ == buf_rows_ && next_ < n_) EVTRACK_RETURN_IF_ERROR(Fill());
    *has = buf_pos_ < buf_rows_;
    if (*has) EVTRACK_RETURN_IF_ERROR(StampOf(buf_row0_ + buf_pos_, buf_[4 * buf_pos_ + 2], t_ns));
    return Status::Ok();
  }

  Status ReadUntil(int64_t t_end_ns, EventStream* out) override {
    while (next_ < n_ || buf_pos_ < buf_rows_) {
      if (buf_pos_ == buf_rows_) EVTRACK_RETURN_IF_ERROR(Fill());
      for (; buf_pos_ < buf_rows_; ++buf_pos_) {
        const double* r = &buf_[4 * buf_pos_];
        int64_t t = 0;
        EVTRACK_RETURN_IF_ERROR(StampOf(buf_row0_ + buf_pos_, r[2], &t));
        if (t >= t_end_ns) return Status::Ok();
        if (t < last_t_)
          return Status::Error(Where(buf_row0_ + buf_pos_) + "timestamp " + FormatSec9(t) +
                               " is before the previous event's " + FormatSec9(last_t_));
        if (!(r[0] >= 0 && r[0] < width_ && r[1] >= 0 && r[1] < height_) || r[0] != std::floor(r[0]) ||
            r[1] != std::floor(r[1]))
          return Status::Error(Where(buf_row0_ + buf_pos_) + "pixel (" + std::to_string(r[0]) + ", " +
                               std::to_string(r[1]) + ") is not an integer pixel of the " +
                               std::to_string(width_) + " x " + std::to_string(height_) + " sensor");
        if (r[3] != 1.0 && r[3] != -1.0 && r[3] != 0.0)
          return Status::Error(Where(buf_row0_ + buf_pos_) + "polarity " + std::to_string(r[3]) +
                               " (expected +1 or -1)");
        last_t_ = t;
        out->Append(static_cast<uint16_t>(r[0]), static_cast<uint16_t>(r[1]), t, r[3] > 0 ? 1 : 0);
      }
    }
    return Status::Ok();
  }
  bool Done() const override { return next_ >= n_ && buf_pos_ >= buf_rows_; }

 private:
  Status Fill() {
    const hsize_t n = std::min<hsize_t>(kSliceRows, n_ - next_);
    buf_.resize(n * 4);
    EVTRACK_RETURN_IF_ERROR(ReadRows(ds_.get(), next_, n, dims_, buf_.data(), path_, name_));
    buf_row0_ = next_;
    buf_rows_ = n;
    buf_pos_ = 0;
    next_ += n;
    return Status::Ok();
  }
  Status StampOf(hsize_t row, double t_s, int64_t* t_ns) const {
    if (!std::isfinite(t_s)) return Status::Error(Where(row) + "non-finite timestamp");
    if (std::fabs(t_s) > kMaxAbsSec)
      return Status::Error(Where(row) + "timestamp " + std::to_string(t_s) + " s is outside +-9e9 s");
    *t_ns = SecToNs(t_s);
    return Status::Ok();
  }
  std::string Where(hsize_t row) const {
    return path_ + ": dataset '" + name_ + "', row " + std::to_string(row) + ": ";
  }
  std::string path_, name_;
  int width_ = 0, height_ = 0;
  h5::Handle file_, ds_;
  std::vector<uint64_t> dims_;
  hsize_t n_ = 0, next_ = 0;
  std::vector<double> buf_;
  hsize_t buf_row0_ = 0, buf_rows_ = 0, buf_pos_ = 0;
  int64_t last_t_ = INT64_MIN;
};

class MvsecDepth : public DepthSource {
 public:
  static Status Open(const std::string& path, std::unique_ptr<MvsecDepth>* out) {
    std::unique_ptr<MvsecDepth> d(new MvsecDepth());
    d->path_ = path;
    EVTRACK_RETURN_IF_ERROR(h5::OpenFileReadOnly(path, &d->file_));
    EVTRACK_RETURN_IF_ERROR(OpenFloatDataset(d->file_.get(), path, kImages, 3, &d->ds_, &d->dims_));
    if (d->dims_[1] == 0 || d->dims_[2] == 0 || d->dims_[1] > 65535 || d->dims_[2] > 65535)
      return Status::Error(path + ": '" + std::string(kImages) + "' frames are " +
                           std::to_string(d->dims_[2]) + " x " + std::to_string(d->dims_[1]) +
                           " (expected 1 .. 65535 pixels a side)");
    EVTRACK_RETURN_IF_ERROR(h5::CheckLoadable(d->ds_.get(), path, kImages, d->dims_[1] * d->dims_[2], 8));
    h5::Handle ts;
    std::vector<uint64_t> tdims;
    EVTRACK_RETURN_IF_ERROR(OpenLoadableFloatDataset(d->file_.get(), path, kStamps, 1, &ts, &tdims));
    if (tdims[0] != d->dims_[0])
      return Status::Error(path + ": '" + std::string(kStamps) + "' has " + std::to_string(tdims[0]) +
                           " stamps for " + std::to_string(d->dims_[0]) + " depth images");
    std::vector<double> t(tdims[0]);
    EVTRACK_RETURN_IF_ERROR(ReadRows(ts.get(), 0, tdims[0], tdims, t.data(), path, kStamps));
    for (size_t i = 0; i < t.size(); ++i) {
      if (!std::isfinite(t[i]) || std::fabs(t[i]) > kMaxAbsSec)
        return Status::Error(path + ": '" + std::string(kStamps) + "' row " + std::to_string(i) +
                             " is not finite or outside +-9e9 s");
      d->stamps_.push_back(SecToNs(t[i]));
    }
    *out = std::move(d);
    return Status::Ok();
  }
  size_t size() const override { return stamps_.size(); }
  int64_t t_ns(size_t i) const override { return stamps_[i]; }
  Status Read(size_t i, std::vector<float>* depth_m) override {
    if (i >= stamps_.size())
      return Status::Error(path_ + ": depth frame " + std::to_string(i) + " out of range");
    std::vector<double> buf(dims_[1] * dims_[2]);
    EVTRACK_RETURN_IF_ERROR(ReadRows(ds_.get(), i, 1, dims_, buf.data(), path_, kImages));
    depth_m->resize(buf.size());
    for (size_t k = 0; k < buf.size(); ++k)
      (*depth_m)[k] = std::isfinite(buf[k]) && buf[k] > 0 ? static_cast<float>(buf[k]) : 0.0f;
    return Status::Ok();
  }
  int width() const { return static_cast<int>(dims_[2]); }
  int height() const { return static_cast<int>(dims_[1]); }

  static constexpr const char* kImages = "davis/left/depth_image_rect";
  static constexpr const char* kStamps = "davis/left/depth_image_rect_ts";

 private:
  std::string path_;
  h5::Handle file_, ds_;
  std::vector<uint64_t> dims_;
  std::vector<int64_t> stamps_;
};

class MvsecSequence : public Sequence {
 public:
  std::string name() const override { return name_; }
  std::string format() const override { return "mvsec"; }
  std::string path() const override { return path_; }
  const StereoRig& rig() const override { return rig_; }
  bool has_right() const override { return has_right_ && rig_.has_right; }
  int64_t t_begin_ns() const override { return t0_; }
  int64_t t_end_ns() const override { return t1_; }
  const Trajectory* groundtruth() const override { return gt_.empty() ? nullptr : &gt_; }
  bool has_depth() const override { return !depth_path_.empty(); }
  Status OpenDepth(std::unique_ptr<DepthSource>* out) const override {
    if (depth_path_.empty()) return Sequence::OpenDepth(out);
    std::unique_ptr<MvsecDepth> d;
    EVTRACK_RETURN_IF_ERROR(MvsecDepth::Open(depth_path_, &d));
    *out = std::move(d);
    return Status::Ok();
  }
  Status OpenEvents(CameraSide side, std::unique_ptr<EventSource>* out) const override {
    if (side == CameraSide::kRight && !has_right_)
      return Status::Error(path_ + ": dataset 'davis/right/events' is missing: this sequence is monocular");
    std::unique_ptr<MvsecEventSource> s;
    EVTRACK_RETURN_IF_ERROR(
        MvsecEventSource::Open(path_, Dataset(side), rig_.raw(side).width, rig_.raw(side).height, &s));
    *out = std::move(s);
    return Status::Ok();
  }
  static std::string Dataset(CameraSide side) {
    return side == CameraSide::kLeft ? "davis/left/events" : "davis/right/events";
  }

  std::string path_, name_, depth_path_;
  StereoRig rig_;
  bool has_right_ = false;
  Trajectory gt_;
  int64_t t0_ = 0, t1_ = 0;
};

Status ReadMvsecPoses(const std::string& path, Trajectory* gt) {
  h5::Handle file, pose, ts;
  EVTRACK_RETURN_IF_ERROR(h5::OpenFileReadOnly(path, &file));
  std::vector<uint64_t> pdims, tdims;
  EVTRACK_RETURN_IF_ERROR(OpenLoadableFloatDataset(file.get(), path, "davis/left/pose", 3, &pose, &pdims));
  EVTRACK_RETURN_IF_ERROR(OpenLoadableFloatDataset(file.get(), path, "davis/left/pose_ts", 1, &ts, &tdims));
  if (pdims[1] != 4 || pdims[2] != 4)
    return Status::Error(path + ": dataset 'davis/left/pose' must be N x 4 x 4");
  if (tdims[0] != pdims[0])
    return Status::Error(path + ": 'davis/left/pose_ts' has " + std::to_string(tdims[0]) + " stamps for " +
                         std::to_string(pdims[0]) + " poses");
  std::vector<double> T(pdims[0] * 16), t(tdims[0]);
  EVTRACK_RETURN_IF_ERROR(ReadRows(pose.get(), 0, pdims[0], pdims, T.data(), path, "davis/left/pose"));
  EVTRACK_RETURN_IF_ERROR(ReadRows(ts.get(), 0, tdims[0], tdims, t.data(), path, "davis/left/pose_ts"));
  Trajectory out;
  for (size_t i = 0; i < t.size(); ++i) {
    Eigen::Matrix4d M;
    for (int k = 0; k < 16; ++k) M(k / 4, k % 4) = T[16 * i + k];
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    if (!M.allFinite() || !std::isfinite(t[i])) continue;  // MVSEC marks missing poses with NaN
    if (std::fabs(t[i]) > kMaxAbsSec)
      return Status::Error(path + ": 'davis/left/pose_ts' row " + std::to_string(i) + " is outside +-9e9 s");
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0)
      return Status::Error(path + ": 'davis/left/pose' row " + std::to_string(i) +
                           " is not a rigid transform");
    const int64_t t_ns = SecToNs(t[i]);
    if (!out.empty() && t_ns <= out.t_end_ns())
      return Status::Error(path + ": 'davis/left/pose_ts' row " + std::to_string(i) + " does not increase");
    out.Append(t_ns, SE3(R, M.topRightCorner<3, 1>()));
  }
  *gt = std::move(out);
  return Status::Ok();
}

}  // namespace

bool H5FileHasDataset(const std::string& path, const std::string& dataset) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  h5::SilenceErrors();
  if (H5Fis_hdf5(path.c_str()) <= 0) return false;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  bool ok = true;
  size_t pos = 0;
  while (ok) {
    pos = dataset.find('/', pos + 1);
    const std::string prefix = dataset.substr(0, pos);
    ok = H5Lexists(f, prefix.c_str(), H5P_DEFAULT) > 0;
    if (pos == std::string::npos) break;
  }
  H5Fclose(f);
  return ok;
}

bool IsMvsecFile(const std::string& path) { return H5FileHasDataset(path, "davis/left/events"); }

std::string MvsecGroundTruthPath(const std::string& data_path) {
  const size_t at = data_path.rfind("_data");
  if (at == std::string::npos) return "";
  return data_path.substr(0, at) + "_gt" + data_path.substr(at + 5);
}

Status OpenMvsecSequence(const std::string& path, const DatasetConfig& config,
                         std::unique_ptr<Sequence>* out) {
  std::unique_ptr<MvsecSequence> seq(new MvsecSequence());
  seq->path_ = path;
  const size_t slash = path.rfind('/');
  seq->name_ = slash == std::string::npos ? path : path.substr(slash + 1);
  bool calibrated = false;
  EVTRACK_RETURN_IF_ERROR(ConfigCalibration(config, &seq->rig_, &calibrated));
  if (!calibrated) {
    seq->rig_ = StereoRig();
    const int w = config.sensor_width > 0 ? config.sensor_width : 346;
    const int h = config.sensor_height > 0 ? config.sensor_height : 260;
    seq->rig_.left.width = seq->rig_.right.width = seq->rig_.rectified.width = w;
    seq->rig_.left.height = seq->rig_.right.height = seq->rig_.rectified.height = h;
    seq->name_ += " (uncalibrated: pass --dataset configs/datasets/mvsec.yaml)";
  }
  seq->has_right_ = H5FileHasDataset(path, "davis/right/events");
  if (!seq->has_right_) seq->rig_.has_right = false;

  std::unique_ptr<MvsecEventSource> left;
  EVTRACK_RETURN_IF_ERROR(MvsecEventSource::Open(path, MvsecSequence::Dataset(CameraSide::kLeft),
                                                 seq->rig_.left.width, seq->rig_.left.height, &left));
  if (left->size() > 0) {
    EVTRACK_RETURN_IF_ERROR(left->TimeOfRow(0, &seq->t0_));
    EVTRACK_RETURN_IF_ERROR(left->TimeOfRow(left->size() - 1, &seq->t1_));
  }
  if (!config.groundtruth_file.empty()) {
    EVTRACK_RETURN_IF_ERROR(ReadConfigGroundtruth(config, config.groundtruth_file, &seq->gt_));
  }
  const std::string gt_path = MvsecGroundTruthPath(path);
  if (!gt_path.empty() && IsFile(gt_path)) {
    if (config.groundtruth_file.empty() && H5FileHasDataset(gt_path, "davis/left/pose"))
      EVTRACK_RETURN_IF_ERROR(ReadMvsecPoses(gt_path, &seq->gt_));
    if (H5FileHasDataset(gt_path, MvsecDepth::kImages)) {
      std::unique_ptr<MvsecDepth> d;
      EVTRACK_RETURN_IF_ERROR(MvsecDepth::Open(gt_path, &d));  // validates shapes and stamps now
      if (d->width() != seq->rig_.rectified.width || d->height() != seq->rig_.rectified.height)
        return Status::Error(gt_path + ": depth images are " + std::to_string(d->width()) + " x " +
                             std::to_string(d->height()) + ", the rectified camera is " +
                             std::to_string(seq->rig_.rectified.width) + " x " +
                             std::to_string(seq->rig_.rectified.height));
      seq->depth_path_ = gt_path;
    }
  }
  ApplyGroundtruthConfig(config, &seq->gt_);
  *out = std::move(seq);
  return Status::Ok();
}

void RegisterMvsecFormat() {
  RegisterSequenceFormat(
      "mvsec", [](const std::string& path) { return IsMvsecFile(path); },
      [](const std::string& path, const SequenceOpenOptions& opts, std::unique_ptr<Sequence>* out) {
        DatasetConfig config;
        EVTRACK_RETURN_IF_ERROR(LoadDatasetConfig(opts.dataset_config, &config));
        return OpenMvsecSequence(path, config, out);
      });
}

}  // namespace evtrack
