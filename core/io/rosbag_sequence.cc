#include "core/io/rosbag_sequence.h"

#include <algorithm>
#include <map>

#include "core/io/calib_readers.h"
#include "core/io/ros_msgs.h"
#include "core/io/tum.h"
#include "core/time.h"

namespace evtrack {

namespace {

constexpr char kEventArray[] = "dvs_msgs/EventArray";
constexpr char kEventPacket[] = "event_camera_msgs/EventPacket";

// VECtor's prophesee_event_msgs/EventArray (ROS1 prophesee_ros_wrapper) has
// dvs_msgs' layout and md5 sum; a connection with another md5 is refused.
constexpr char kPropheseeArray[] = "prophesee_event_msgs/EventArray";
constexpr char kEventArrayMd5[] = "5e8beee5a6c107e504c2e78903c224b8";
bool IsEventArray(const std::string& t) { return t == kEventArray || t == kPropheseeArray; }
bool IsEventType(const std::string& t) { return IsEventArray(t) || t == kEventPacket; }
bool IsPoseType(const std::string& t) { return t == "geometry_msgs/PoseStamped" || t == "nav_msgs/Odometry"; }

std::string MsgWhere(const BagIndex& idx, const BagMessage& m) {
  return idx.path + ": chunk at byte " + std::to_string(m.chunk_pos) + ", message at offset " +
         std::to_string(m.offset_in_chunk) + " on '" + m.connection->topic + "': ";
}

class BagEventSource : public EventSource {
 public:
  BagEventSource(std::unique_ptr<BagCursor> cursor, int width, int height)
      : cursor_(std::move(cursor)), width_(width), height_(height) {}

  Status ReadUntil(int64_t t_end_ns, EventStream* out) override {
    const size_t out0 = out->size();
    // Fast path (no copy): with nothing pending, messages are decoded straight
    // into *out; only the tail of the last one (t >= t_end) is kept back.
    while (!cursor_done_ && head_ == pending_.size() && !unsorted_) {
      BagMessage m;
      if (!cursor_->Next(&m)) {
        if (!cursor_->status().ok()) return cursor_->status();
        cursor_done_ = true;
        break;
      }
      const size_t before = out->size();
      pending_.Clear();
      head_ = 0;
      EVTRACK_RETURN_IF_ERROR(Decode(m, out));
      const auto& t = out->t_ns();
      if (before > 0 && out->size() > before && t[before] < t[before - 1]) {
        // Overlaps what this call decoded before: sort all of it together.
        pending_.Append(out->SliceIndex(out0, out->size()));
        TruncateTo(out, out0);
        unsorted_ = true;
        break;
      }
      if (out->size() > before && t.back() >= t_end_ns) {
        size_t k = std::lower_bound(t.begin() + before, t.end(), t_end_ns) - t.begin();
        if (!std::is_sorted(t.begin() + before, t.end())) k = before, unsorted_ = true;
        pending_.Append(out->SliceIndex(k, out->size()));
        TruncateTo(out, k);
        break;
      }
    }
    while (!cursor_done_ && (head_ == pending_.size() || pending_.t_back_ns() < t_end_ns)) {
      if (head_ == pending_.size() && head_ > 0) {
        pending_.Clear();
        head_ = 0;
      }
      BagMessage m;
      if (!cursor_->Next(&m)) {
        if (!cursor_->status().ok()) return cursor_->status();
        cursor_done_ = true;
        break;
      }
      const size_t before = pending_.size();
      EVTRACK_RETURN_IF_ERROR(Decode(m, &pending_));
      if (before > 0 && pending_.size() > before && pending_.t_ns()[before] < pending_.t_ns()[before - 1])
        unsorted_ = true;
    }
    if (unsorted_) {
      // Messages overlapping in time: sort what is not delivered yet.
      EventStream rest;
      rest.Append(pending_.SliceIndex(head_, pending_.size()));
      rest.SortByTime();
      pending_ = std::move(rest);
      head_ = 0;
      unsorted_ = false;
    }
    const auto& t = pending_.t_ns();
    const size_t k = std::lower_bound(t.begin() + head_, t.end(), t_end_ns) - t.begin();
    if (k > head_) out->Append(pending_.SliceIndex(head_, k));
    head_ = k;
    if (head_ > (1u << 20) && head_ * 2 > pending_.size()) {
      pending_.KeepLatest(pending_.size() - head_);
      head_ = 0;
    }
    // Overlapping messages are merged only while not delivered: an event
    // older than one already handed out is an error, never a silent reorder.
    const int64_t* td = out->t_ns().data();
    for (size_t i = out0; i < out->size(); ++i) {
      if (td[i] < last_t_) {
        const std::string msg = cursor_->index().path + ": event " + std::to_string(delivered_ + i - out0) +
                                " (t " + FormatSec9(td[i]) + " s) is older than an event already read (t " +
                                FormatSec9(last_t_) +
                                " s): messages overlap in time by more than one message";
        out->Truncate(out0);
        return Status::Error(msg);
      }
      last_t_ = td[i];
    }
    delivered_ += out->size() - out0;
    return Status::Ok();
  }
  bool Done() const override { return cursor_done_ && head_ == pending_.size(); }
  Status PeekNextTime(bool* has, int64_t* t_ns) override {
    if (head_ == pending_.size() && !cursor_done_) {
      EventStream none;
      EVTRACK_RETURN_IF_ERROR(ReadUntil(INT64_MIN, &none));  // decodes the next message into pending_
    }
    *has = head_ < pending_.size();
    if (*has) *t_ns = pending_.t_ns()[head_];
    return Status::Ok();
  }

 private:
  static void TruncateTo(EventStream* s, size_t n) { s->Truncate(n); }

  // Decodes one message, appending to *dst (nothing on error).
  Status Decode(const BagMessage& m, EventStream* dst) {
    const size_t n0 = dst->size();
    const Status s = DecodeInto(m, dst);
    if (!s.ok()) dst->Truncate(n0);
    return s;
  }
  Status DecodeInto(const BagMessage& m, EventStream* dst) {
    EventStream& pending_ = *dst;  // (named as the buffer it usually is)
    const size_t before = pending_.size();
    uint32_t w = width_, h = height_;
    if (IsEventArray(m.connection->type)) {
      if (m.connection->type == kPropheseeArray && !m.connection->md5sum.empty() &&
          m.connection->md5sum != "*" && m.connection->md5sum != kEventArrayMd5)
        return Status::Error(MsgWhere(cursor_->index(), m) + "prophesee_event_msgs/EventArray with md5sum " +
                             m.connection->md5sum + " (expected " + kEventArrayMd5 +
                             ", the ROS1 layout of dvs_msgs/EventArray): unknown message layout");
      EventArrayInfo info;
      const Status s = DecodeEventArray(m.data, m.size, &pending_, &info);
      if (!s.ok()) return Status::Error(MsgWhere(cursor_->index(), m) + s.message());
      if (w == 0) w = info.width, h = info.height;
    } else if (m.connection->type == kEventPacket) {
      EventPacketMsg pk;
      Status s = DecodeEventPacket(m.data, m.size, &pk);
      if (!s.ok()) return Status::Error(MsgWhere(cursor_->index(), m) + s.message());
      if (pk.encoding != "evt3")
        return Status::Error(MsgWhere(cursor_->index(), m) + "event_camera_msgs/EventPacket encoding '" +
                             pk.encoding + "' is not supported (only evt3)");
      if (w == 0) w = pk.width, h = pk.height;
      s = evt3_.Decode(pk.events, pk.events_size, pk.is_bigendian, w, h, pk.header.stamp_ns, &pending_);
      if (!s.ok())
        return Status::Error(MsgWhere(cursor_->index(), m) + s.message() + " (events start at byte " +
                             std::to_string(pk.events_offset) + " of the message)");
    } else {
      return Status::Error(
          MsgWhere(cursor_->index(), m) + "type '" + m.connection->type +
          "' carries no events (expected dvs_msgs/EventArray or event_camera_msgs/EventPacket)");
    }
    if (w > 0 && h > 0) {
      const uint16_t* xs = pending_.x().data();
      const uint16_t* ys = pending_.y().data();
      for (size_t i = before; i < pending_.size(); ++i) {
        if (xs[i] >= w || ys[i] >= h)
          return Status::Error(MsgWhere(cursor_->index(), m) + "event " + std::to_string(i - before) +
                               " at (x " + std::to_string(xs[i]) + ", y " + std::to_string(ys[i]) +
                               ") is outside the " + std::to_string(w) + " x " + std::to_string(h) +
                               " sensor");
      }
    }
    return Status::Ok();
  }

  std::unique_ptr<BagCursor> cursor_;
  int width_, height_;
  Evt3Decoder evt3_;
  EventStream pending_;
  size_t head_ = 0;
  bool cursor_done_ = false;
  bool unsorted_ = false;
  int64_t last_t_ = INT64_MIN;  // of the last event delivered
  uint64_t delivered_ = 0;
};

class BagSequence : public Sequence {
 public:
  std::string name() const override { return name_; }
  std::string format() const override { return "rosbag"; }
  std::string path() const override { return path_; }
  const StereoRig& rig() const override { return rig_; }
  bool has_right() const override { return !right_topic_.empty() && rig_.has_right; }
  int64_t t_begin_ns() const override { return bag_->index().t_begin_ns(); }
  int64_t t_end_ns() const override { return bag_->index().t_end_ns(); }
  const Trajectory* groundtruth() const override { return gt_.empty() ? nullptr : &gt_; }
  std::vector<TopicInfo> topics() const override { return topics_; }

  Status OpenEvents(CameraSide side, std::unique_ptr<EventSource>* out) const override {
    const std::string& topic = side == CameraSide::kLeft ? left_topic_ : right_topic_;
    if (topic.empty()) {
      std::string list;
      for (const BagConnection& c : bag_->index().connections)
        if (IsEventType(c.type)) list += (list.empty() ? "" : ", ") + c.topic;
      return Status::Error(
          path_ + ": no " + (side == CameraSide::kLeft ? "left" : "right") + " event topic (looked for '" +
          (side == CameraSide::kLeft ? config_.left_events_topic : config_.right_events_topic) +
          "'; event topics in the bag: " + (list.empty() ? "none" : list) + ")" +
          (side == CameraSide::kRight ? ": this sequence is monocular" : ""));
    }
    return OpenBagEventSource(*bag_, topic, rig_.raw(side).width, rig_.raw(side).height, out);
  }

  bool KnownEventCounts(CameraSide side, EventCounts* c) const override {
    const std::string& topic = side == CameraSide::kLeft ? left_topic_ : right_topic_;
    if (!topic.empty()) return false;  // must decode
    *c = EventCounts();                // no topic: no events
    return true;
  }

  static Status Open(const std::string& path, const DatasetConfig& config, std::unique_ptr<Sequence>* out) {
    std::unique_ptr<BagSequence> seq(new BagSequence());
    seq->path_ = path;
    seq->config_ = config;
    EVTRACK_RETURN_IF_ERROR(BagReader::Open(path, &seq->bag_));
    const BagIndex& idx = seq->bag_->index();

    // Topics with merged counts.
    std::map<std::string, TopicInfo> topics;
    for (const BagConnection& c : idx.connections) {
      TopicInfo& t = topics[c.topic];
      t.name = c.topic;
      if (t.type.empty()) t.type = c.type;
      t.messages += idx.MessageCount(c.id);
    }
    for (auto& [name, t] : topics) seq->topics_.push_back(t);

    // Event topics.
    // (A topic whose connections carry no messages is no event source.)
    auto has_events = [&](const BagConnection& c) {
      return IsEventType(c.type) && idx.MessageCount(c.id) > 0;
    };
    auto pick = [&](const std::string& wanted, const char* side_word) -> std::string {
      for (const BagConnection& c : idx.connections)
        if (c.topic == wanted && has_events(c)) return c.topic;
      for (const BagConnection& c : idx.connections)
        if (has_events(c) && c.topic.find(side_word) != std::string::npos) return c.topic;
      return "";
    };
    seq->left_topic_ = pick(config.left_events_topic, "left");
    seq->right_topic_ = pick(config.right_events_topic, "right");
    if (seq->left_topic_.empty()) {
      std::vector<std::string> ev;
      for (const BagConnection& c : idx.connections)
        if (has_events(c) && std::find(ev.begin(), ev.end(), c.topic) == ev.end()) ev.push_back(c.topic);
      if (ev.size() == 1 && seq->right_topic_.empty()) seq->left_topic_ = ev[0];
    }
    if (seq->right_topic_ == seq->left_topic_) seq->right_topic_.clear();

    // Calibration.
    bool calibrated = false;
    EVTRACK_RETURN_IF_ERROR(ConfigCalibration(config, &seq->rig_, &calibrated));
    const std::string& src = config.calibration_source;
    if (!calibrated && (src == "auto" || src == "camera_info")) {
      RosCameraCalib l, r;
      bool has_l = false, has_r = false;
      EVTRACK_RETURN_IF_ERROR(ReadCameraInfo(*seq->bag_, config.left_camera_info_topic, &l, &has_l));
      EVTRACK_RETURN_IF_ERROR(ReadCameraInfo(*seq->bag_, config.right_camera_info_topic, &r, &has_r));
      if (has_l && has_r) {
        EVTRACK_RETURN_IF_ERROR(RigFromRosCameras(l, r, path + ": camera_info topics", &seq->rig_));
        calibrated = true;
      } else if (has_l && seq->right_topic_.empty()) {
        seq->rig_ = StereoRig();
        seq->rig_.left = l.camera;
        seq->rig_.has_right = false;
        EVTRACK_RETURN_IF_ERROR(seq->rig_.ComputeRectification());
        calibrated = true;
      } else if (src == "camera_info") {
        return Status::Error(path + ": no sensor_msgs/CameraInfo on '" + config.left_camera_info_topic +
                             "' and '" + config.right_camera_info_topic +
                             "' (calibration.source is camera_info)");
      }
    }
    if (!calibrated) {
      // Sensor size only, from the first event message (or the config).
      seq->rig_ = StereoRig();
      seq->rig_.left.width = seq->rig_.right.width = config.sensor_width;
      seq->rig_.left.height = seq->rig_.right.height = config.sensor_height;
      if (!seq->left_topic_.empty() && config.sensor_width == 0)
        EVTRACK_RETURN_IF_ERROR(SensorSize(*seq->bag_, seq->left_topic_, &seq->rig_.left));
      if (!seq->right_topic_.empty() && config.sensor_width == 0)
        EVTRACK_RETURN_IF_ERROR(SensorSize(*seq->bag_, seq->right_topic_, &seq->rig_.right));
      seq->rig_.rectified = seq->rig_.left;
    }
    if (seq->right_topic_.empty()) seq->rig_.has_right = false;

    // Ground truth.
    if (!config.groundtruth_file.empty()) {
      EVTRACK_RETURN_IF_ERROR(ReadConfigGroundtruth(config, config.groundtruth_file, &seq->gt_));
    } else {
      std::string gt_topic = config.groundtruth_topic;
      if (gt_topic.empty()) {
        for (const char* t : {"/optitrack/davis_stereo", "/davis/left/pose", "/davis/left/odometry"})
          for (const BagConnection& c : idx.connections)
            if (gt_topic.empty() && c.topic == t && IsPoseType(c.type)) gt_topic = t;
        for (const BagConnection& c : idx.connections)
          if (gt_topic.empty() && IsPoseType(c.type)) gt_topic = c.topic;
      }
      if (!gt_topic.empty()) EVTRACK_RETURN_IF_ERROR(ReadPoses(*seq->bag_, gt_topic, &seq->gt_));
    }
    ApplyGroundtruthConfig(config, &seq->gt_);

    const size_t slash = path.rfind('/');
    std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
    if (base.size() > 4 && base.substr(base.size() - 4) == ".bag") base.resize(base.size() - 4);
    seq->name_ = base + (calibrated ? "" : " (uncalibrated: pass --dataset configs/datasets/X.yaml)");
    *out = std::move(seq);
    return Status::Ok();
  }

 private:
  static Status ReadCameraInfo(const BagReader& bag, const std::string& topic, RosCameraCalib* cal,
                               bool* found) {
    *found = false;
    if (bag.index().ConnectionsOnTopic(topic).empty()) return Status::Ok();
    BagFilter f;
    f.topics = {topic};
    std::unique_ptr<BagCursor> cur;
    EVTRACK_RETURN_IF_ERROR(bag.OpenCursor(f, &cur));
    BagMessage m;
    if (!cur->Next(&m)) return cur->status();
    if (m.connection->type != "sensor_msgs/CameraInfo")
      return Status::Error(MsgWhere(bag.index(), m) + "expected sensor_msgs/CameraInfo, the topic has '" +
                           m.connection->type + "'");
    CameraInfoMsg ci;
    const Status s = DecodeCameraInfo(m.data, m.size, &ci);
    if (!s.ok()) return Status::Error(MsgWhere(bag.index(), m) + s.message());
    if (ci.K[0] <= 0) return Status::Ok();  // an all-zero CameraInfo: treat as absent
    PinholeCamera& c = cal->camera;
    c.width = static_cast<int>(ci.width);
    c.height = static_cast<int>(ci.height);
    c.fx = ci.K[0];
    c.fy = ci.K[4];
    c.cx = ci.K[2];
    c.cy = ci.K[5];
    const std::string model = ci.distortion_model.empty() ? "plumb_bob" : ci.distortion_model;
    if (!ParseDistortionModel(model, &c.distortion))
      return Status::Error(MsgWhere(bag.index(), m) + "unknown distortion model '" + model + "'");
    c.coeffs = ci.D;
    if (c.distortion == DistortionModel::kRadTan && c.coeffs.size() > 5) c.coeffs.resize(5);
    for (int i = 0; i < 9; ++i) cal->R(i / 3, i % 3) = ci.R[i];
    for (int i = 0; i < 12; ++i) cal->P(i / 4, i % 4) = ci.P[i];
    const Status cs = c.Check();
    if (!cs.ok()) return Status::Error(MsgWhere(bag.index(), m) + cs.message());
    *found = true;
    return Status::Ok();
  }

  static Status SensorSize(const BagReader& bag, const std::string& topic, PinholeCamera* cam) {
    BagFilter f;
    f.topics = {topic};
    std::unique_ptr<BagCursor> cur;
    EVTRACK_RETURN_IF_ERROR(bag.OpenCursor(f, &cur));
    BagMessage m;
    if (!cur->Next(&m)) return cur->status();
    if (IsEventArray(m.connection->type)) {
      EventStream tmp;
      EventArrayInfo info;
      const Status s = DecodeEventArray(m.data, m.size, &tmp, &info);
      if (!s.ok()) return Status::Error(MsgWhere(bag.index(), m) + s.message());
      cam->width = static_cast<int>(info.width);
      cam->height = static_cast<int>(info.height);
    } else {
      EventPacketMsg pk;
      const Status s = DecodeEventPacket(m.data, m.size, &pk);
      if (!s.ok()) return Status::Error(MsgWhere(bag.index(), m) + s.message());
      cam->width = static_cast<int>(pk.width);
      cam->height = static_cast<int>(pk.height);
    }
    return Status::Ok();
  }

  static Status ReadPoses(const BagReader& bag, const std::string& topic, Trajectory* gt) {
    BagFilter f;
    f.topics = {topic};
    std::unique_ptr<BagCursor> cur;
    EVTRACK_RETURN_IF_ERROR(bag.OpenCursor(f, &cur));
    BagMessage m;
    std::vector<StampedPose> poses;
    while (cur->Next(&m)) {
      PoseMsg p;
      Status s;
      if (m.connection->type == "geometry_msgs/PoseStamped")
        s = DecodePoseStamped(m.data, m.size, &p);
      else if (m.connection->type == "nav_msgs/Odometry")
        s = DecodeOdometry(m.data, m.size, &p);
      else
        return Status::Error(MsgWhere(bag.index(), m) + "ground-truth topic has type '" + m.connection->type +
                             "' (expected geometry_msgs/PoseStamped or nav_msgs/Odometry)");
      if (!s.ok()) return Status::Error(MsgWhere(bag.index(), m) + s.message());
      if (!p.position.allFinite() || !p.orientation.coeffs().allFinite() || p.orientation.norm() < 1e-9)
        return Status::Error(MsgWhere(bag.index(), m) + "non-finite or zero pose");
      poses.push_back({p.header.stamp_ns, SE3(p.orientation.normalized(), p.position)});
    }
    EVTRACK_RETURN_IF_ERROR(cur->status());
    std::stable_sort(poses.begin(), poses.end(),
                     [](const StampedPose& a, const StampedPose& b) { return a.t_ns < b.t_ns; });
    Trajectory t;
    for (const StampedPose& p : poses)
      if (t.empty() || p.t_ns > t.t_end_ns()) t.Append(p.t_ns, p.T_world_cam);
    *gt = std::move(t);
    return Status::Ok();
  }

  std::string path_, name_;
  DatasetConfig config_;
  std::unique_ptr<BagReader> bag_;
  std::string left_topic_, right_topic_;
  StereoRig rig_;
  Trajectory gt_;
  std::vector<TopicInfo> topics_;
};

}  // namespace

Status OpenBagEventSource(const BagReader& bag, const std::string& topic, int width, int height,
                          std::unique_ptr<EventSource>* out) {
  BagFilter f;
  f.topics = {topic};
  std::unique_ptr<BagCursor> cur;
  EVTRACK_RETURN_IF_ERROR(bag.OpenCursor(f, &cur));
  out->reset(new BagEventSource(std::move(cur), width, height));
  return Status::Ok();
}

Status OpenBagSequence(const std::string& path, const DatasetConfig& config, std::unique_ptr<Sequence>* out) {
  return BagSequence::Open(path, config, out);
}

void RegisterRosbagFormat() {
  RegisterSequenceFormat(
      "rosbag", [](const std::string& path) { return LooksLikeBag(path); },
      [](const std::string& path, const SequenceOpenOptions& opts, std::unique_ptr<Sequence>* out) {
        DatasetConfig config;
        EVTRACK_RETURN_IF_ERROR(LoadDatasetConfig(opts.dataset_config, &config));
        return OpenBagSequence(path, config, out);
      });
}

}  // namespace evtrack
