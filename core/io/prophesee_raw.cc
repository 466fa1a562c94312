#include "core/io/prophesee_raw.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/io/path_util.h"
#include "core/io/tum.h"

namespace evtrack {

namespace {

constexpr size_t kMaxHeaderBytes = 1 << 20;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}
bool ParseInt(const std::string& s, int* v) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  *v = std::stoi(s);
  return true;
}
// "1280x720" -> 1280, 720.
bool ParseGeometry(const std::string& s, int* w, int* h) {
  const size_t x = s.find('x');
  return x != std::string::npos && ParseInt(Trim(s.substr(0, x)), w) && ParseInt(Trim(s.substr(x + 1)), h);
}

// Known sensors by plugin name or sensor generation (OpenEB's HAL plugins).
bool SensorSizeByName(const std::string& plugin, const std::string& generation, int* w, int* h,
                      std::string* from) {
  const std::string p = Lower(plugin);
  struct Known {
    const char* key;
    int w, h;
  };
  static const Known kPlugins[] = {{"imx636", 1280, 720}, {"imx646", 1280, 720}, {"gen41", 1280, 720},
                                   {"gen4", 1280, 720},   {"genx320", 320, 320}, {"imx8", 320, 320},
                                   {"gen31", 640, 480},   {"gen3", 640, 480}};
  for (const Known& k : kPlugins) {
    if (!p.empty() && p.find(k.key) != std::string::npos) {
      *w = k.w, *h = k.h;
      *from = "plugin_name " + plugin;
      return true;
    }
  }
  const std::string g = Trim(generation);
  if (g == "4" || g == "4.0" || g == "4.1" || g == "4.2") {
    *w = 1280, *h = 720;
  } else if (g == "3" || g == "3.0" || g == "3.1") {
    *w = 640, *h = 480;
  } else if (g == "320") {
    *w = 320, *h = 320;
  } else {
    return false;
  }
  *from = "sensor_generation " + g;
  return true;
}

bool FileSize(const std::string& path, uint64_t* size) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  *size = static_cast<uint64_t>(st.st_size);
  return true;
}

class RawSequence : public Sequence {
 public:
  std::string name() const override { return name_; }
  std::string format() const override { return "prophesee_raw"; }
  std::string path() const override { return path_; }
  const StereoRig& rig() const override { return rig_; }
  bool has_right() const override { return false; }
  int64_t t_begin_ns() const override { return summary_.t_first_ns; }
  int64_t t_end_ns() const override { return summary_.t_last_ns; }
  const Trajectory* groundtruth() const override { return gt_.empty() ? nullptr : &gt_; }
  Status OpenEvents(CameraSide side, std::unique_ptr<EventSource>* out) const override {
    if (side == CameraSide::kRight) return Status::Error(path_ + ": a RAW file holds one camera (monocular)");
    std::unique_ptr<PropheseeRawReader> r;
    EVTRACK_RETURN_IF_ERROR(PropheseeRawReader::Open(path_, header_, &r));
    *out = std::move(r);
    return Status::Ok();
  }
  bool KnownEventCounts(CameraSide side, EventCounts* c) const override {
    *c = EventCounts();
    if (side == CameraSide::kLeft) {
      c->total = summary_.stats.cd_events;
      c->positive = summary_.stats.positive;
      c->negative = c->total - c->positive;
    }
    return true;
  }
  std::vector<TopicInfo> topics() const override {
    const std::string enc = EvtEncodingName(header_.encoding);
    return {{"cd", enc + " change-detection events", summary_.stats.cd_events},
            {"ext_trigger", enc + " EXT_TRIGGER", summary_.stats.triggers}};
  }
  std::vector<std::string> notes() const override { return summary_.Notes(path_, header_); }
  int64_t trigger_count() const override { return static_cast<int64_t>(summary_.stats.triggers); }

  std::string path_, name_;
  PropheseeRawHeader header_;
  PropheseeRawSummary summary_;
  StereoRig rig_;
  Trajectory gt_;
};

}  // namespace

std::string PropheseeRawHeader::Field(const std::string& key) const {
  for (const auto& f : fields)
    if (f.first == key) return f.second;
  return "";
}

Status ReadPropheseeRawHeader(const std::string& path, int fallback_width, int fallback_height,
                              PropheseeRawHeader* out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status::Error(path + ": cannot open file (" + std::strerror(errno) + ")");
  PropheseeRawHeader h;
  std::string line;
  uint64_t pos = 0, line_start = 0;
  bool in_line = false;
  for (;;) {
    const int c = std::fgetc(f);
    if (c == EOF) {
      std::fclose(f);
      if (in_line)
        return Status::Error(path + ": truncated header: the line at byte " + std::to_string(line_start) +
                             " has no end (file ends at byte " + std::to_string(pos) + ")");
      break;
    }
    if (!in_line) {
      if (c != '%') {
        std::fclose(f);
        break;
      }
      in_line = true;
      line_start = pos;
      line.clear();
    }
    ++pos;
    if (c == '\n') {
      in_line = false;
      const std::string body = Trim(line.substr(1));  // without '%'
      if (body == "end") {
        std::fclose(f);
        break;
      }
      const size_t sp = body.find_first_of(" \t");
      const std::string key = Lower(sp == std::string::npos ? body : body.substr(0, sp));
      const std::string value = sp == std::string::npos ? "" : Trim(body.substr(sp + 1));
      if (!key.empty()) h.fields.emplace_back(key, value);
      continue;
    }
    line.push_back(static_cast<char>(c));
    if (pos > kMaxHeaderBytes) {
      std::fclose(f);
      return Status::Error(path + ": header longer than " + std::to_string(kMaxHeaderBytes) +
                           " bytes (not a RAW file?)");
    }
  }
  h.data_offset = in_line ? line_start : pos;
  // Encoding.
  const std::string fmt = h.Field("format");
  const std::string evt = h.Field("evt");
  bool legacy = Lower(h.Field("endianness")) == "legacy";
  std::string enc_name;
  int fw = 0, fh = 0;
  if (!fmt.empty()) {
    size_t a = 0;
    bool first = true;
    while (a <= fmt.size()) {
      size_t b = fmt.find(';', a);
      if (b == std::string::npos) b = fmt.size();
      const std::string part = Trim(fmt.substr(a, b - a));
      if (first) {
        enc_name = Lower(part);
        first = false;
      } else if (part.rfind("width=", 0) == 0) {
        ParseInt(part.substr(6), &fw);
      } else if (part.rfind("height=", 0) == 0) {
        ParseInt(part.substr(7), &fh);
      } else if (Lower(part) == "endianness=legacy") {
        legacy = true;
      }
      a = b + 1;
    }
  } else if (!evt.empty()) {
    enc_name = evt == "2.0" || evt == "2"   ? "evt2"
               : evt == "2.1"               ? "evt21"
               : evt == "3.0" || evt == "3" ? "evt3"
                                            : "evt " + evt;
  } else {
    return Status::Error(path + ": no '% evt' or '% format' line in the header (bytes 0.." +
                         std::to_string(h.data_offset) +
                         "): not a Prophesee RAW file, or an unsupported one");
  }
  if (enc_name == "evt2" || enc_name == "evt20") {
    h.encoding = EvtEncoding::kEvt2;
  } else if (enc_name == "evt21") {
    h.encoding = legacy ? EvtEncoding::kEvt21Legacy : EvtEncoding::kEvt21;
  } else if (enc_name == "evt3" || enc_name == "evt30") {
    h.encoding = EvtEncoding::kEvt3;
  } else {
    return Status::Error(path + ": unsupported event encoding '" + (fmt.empty() ? evt : fmt) +
                         "' in the header (supported: EVT 2.0, 2.1, 3.0)");
  }
  // Geometry.
  int w = 0, hh = 0;
  if (ParseGeometry(h.Field("geometry"), &w, &hh)) {
    h.geometry_from = "geometry";
  } else if (fw > 0 && fh > 0) {
    w = fw, hh = fh;
    h.geometry_from = "format";
  } else if (ParseInt(h.Field("width"), &w) && ParseInt(h.Field("height"), &hh)) {
    h.geometry_from = "width/height";
  } else if (SensorSizeByName(h.Field("plugin_name"), h.Field("sensor_generation"), &w, &hh,
                              &h.geometry_from)) {
  } else if (fallback_width > 0 && fallback_height > 0) {
    w = fallback_width, hh = fallback_height;
    h.geometry_from = "dataset config";
  } else {
    return Status::Error(
        path +
        ": the header gives no sensor size (no '% geometry', no width/height in '% format', "
        "no known plugin_name or sensor_generation): set sensor.width/height in a dataset config");
  }
  if (w <= 0 || hh <= 0 || w > 2048 || hh > 2048)
    return Status::Error(path + ": sensor size " + std::to_string(w) + " x " + std::to_string(hh) +
                         " (from " + h.geometry_from + ") is outside 1..2048");
  h.width = w;
  h.height = hh;
  *out = std::move(h);
  return Status::Ok();
}

bool IsPropheseeRawFile(const std::string& path) {
  uint64_t size = 0;
  if (!FileSize(path, &size) || size < 2) return false;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char buf[4096];
  const size_t n = std::fread(buf, 1, sizeof(buf), f);
  std::fclose(f);
  if (n < 2 || buf[0] != '%') return false;
  if (path::EndsWith(Lower(path), ".raw")) return true;
  // Header lines naming an encoding.
  const std::string head(buf, n);
  size_t at = 0;
  while (at < head.size() && head[at] == '%') {
    const size_t nl = head.find('\n', at);
    const std::string l = Lower(head.substr(at, nl == std::string::npos ? std::string::npos : nl - at));
    if (l.rfind("% evt ", 0) == 0 || l.rfind("% format evt", 0) == 0) return true;
    if (nl == std::string::npos) break;
    at = nl + 1;
  }
  return false;
}

PropheseeRawReader::PropheseeRawReader(const std::string& path, const PropheseeRawHeader& header)
    : path_(path), header_(header), decoder_(header.encoding, header.width, header.height) {}

PropheseeRawReader::~PropheseeRawReader() {
  if (file_) std::fclose(file_);
}

Status PropheseeRawReader::Open(const std::string& path, const PropheseeRawHeader& header,
                                std::unique_ptr<PropheseeRawReader>* out) {
  std::unique_ptr<PropheseeRawReader> r(new PropheseeRawReader(path, header));
  r->file_ = std::fopen(path.c_str(), "rb");
  if (!r->file_) return Status::Error(path + ": cannot open file (" + std::strerror(errno) + ")");
  if (std::fseek(r->file_, static_cast<long>(header.data_offset), SEEK_SET) != 0)
    return Status::Error(path + ": cannot seek to the event data at byte " +
                         std::to_string(header.data_offset));
  *out = std::move(r);
  return Status::Ok();
}

Status PropheseeRawReader::ReadChunk(EventStream* out, std::vector<EvtTrigger>* triggers, bool* eof) {
  if (file_eof_) {
    *eof = true;
    return Status::Ok();
  }
  const size_t wb = EvtWordBytes(header_.encoding);
  const size_t want = std::max(chunk_bytes_ / wb, size_t{1}) * wb;
  buf_.resize(carry_ + want);
  const size_t got = std::fread(buf_.data() + carry_, 1, want, file_);
  if (got < want) {
    if (std::ferror(file_))
      return Status::Error(path_ + ": read error at byte " +
                           std::to_string(header_.data_offset + decoder_.bytes_decoded() + carry_));
    file_eof_ = true;
  }
  const size_t have = carry_ + got;
  const size_t used = decoder_.Decode(buf_.data(), have, out, triggers);
  carry_ = have - used;
  if (carry_ > 0) std::memmove(buf_.data(), buf_.data() + used, carry_);
  if (file_eof_) {
    trailing_bytes_ = carry_;
    *eof = true;
  } else {
    *eof = false;
  }
  return Status::Ok();
}

Status PropheseeRawReader::ReadUntil(int64_t t_end_ns, EventStream* out) {
  bool resort = false;
  while (!eof_ && (head_ == pending_.size() || pending_.t_back_ns() < t_end_ns)) {
    // Everything pending is below t_end_ns: drop what was delivered before
    // decoding the next chunk, so pending_ stays within about two chunks (its
    // storage reused, never regrown) and each event moves at most once.
    if (head_ == pending_.size()) {
      pending_.Clear();
    } else if (head_ > 0) {
      pending_.KeepLatest(pending_.size() - head_);
    }
    head_ = 0;
    const size_t before = pending_.size();
    EVTRACK_RETURN_IF_ERROR(ReadChunk(&pending_, nullptr, &eof_));
    if (pending_.size() > before) {
      const auto& t = pending_.t_ns();
      const int64_t prev = before > head_ ? t[before - 1] : last_delivered_ns_;
      if (t[before] < prev || !std::is_sorted(t.begin() + before, t.end())) resort = true;
    }
  }
  if (resort) {
    // Sort what is not delivered yet; events older than the last delivered
    // one take its time (the output must not go back).
    EventStream rest;
    rest.Reserve(pending_.size() - head_);
    for (size_t i = head_; i < pending_.size(); ++i) {
      Event e = pending_[i];
      if (e.t_ns < last_delivered_ns_) {
        e.t_ns = last_delivered_ns_;
        ++late_;
      }
      rest.Append(e);
    }
    rest.SortByTime();
    pending_ = std::move(rest);
    head_ = 0;
  }
  const auto& t = pending_.t_ns();
  const size_t k = std::lower_bound(t.begin() + head_, t.end(), t_end_ns) - t.begin();
  if (k > head_) {
    out->Append(pending_.SliceIndex(head_, k));
    last_delivered_ns_ = t[k - 1];
  }
  head_ = k;
  return Status::Ok();
}

Status PropheseeRawReader::PeekNextTime(bool* has, int64_t* t_ns) {
  // Decode until something is pending (sorting like ReadUntil would).
  EventStream none;
  while (head_ == pending_.size() && !eof_) EVTRACK_RETURN_IF_ERROR(ReadUntil(INT64_MIN, &none));
  if (head_ < pending_.size()) {
    int64_t t = pending_.t_ns()[head_];
    *t_ns = std::max(t, last_delivered_ns_);
    *has = true;
  } else {
    *has = false;
  }
  return Status::Ok();
}

std::vector<std::string> PropheseeRawSummary::Notes(const std::string& path,
                                                    const PropheseeRawHeader& header) const {
  std::vector<std::string> n;
  const std::string enc = EvtEncodingName(header.encoding);
  if (stats.unknown_words > 0)
    n.push_back(path + ": " + std::to_string(stats.unknown_words) + " " + enc +
                " word(s) of a reserved type skipped (the first at byte " +
                std::to_string(header.data_offset + static_cast<uint64_t>(stats.first_unknown_byte)) + ")");
  if (trailing_bytes > 0)
    n.push_back(path + ": truncated last word: " + std::to_string(trailing_bytes) + " byte(s) at byte " +
                std::to_string(file_bytes - trailing_bytes) + " ignored");
  if (stats.no_time > 0)
    n.push_back(path + ": " + std::to_string(stats.no_time) +
                " event(s) before the first time-high word skipped");
  if (stats.out_of_geometry > 0)
    n.push_back(path + ": " + std::to_string(stats.out_of_geometry) + " event(s) outside the " +
                std::to_string(header.width) + " x " + std::to_string(header.height) + " sensor dropped");
  if (unsorted_events > 0)
    n.push_back(path + ": " + std::to_string(unsorted_events) +
                " event(s) earlier than an event before them (delivered sorted)");
  return n;
}

Status ScanPropheseeRaw(const std::string& path, const PropheseeRawHeader& header, PropheseeRawSummary* out) {
  PropheseeRawSummary s;
  if (!FileSize(path, &s.file_bytes)) return Status::Error(path + ": cannot open file");
  std::unique_ptr<PropheseeRawReader> r;
  EVTRACK_RETURN_IF_ERROR(PropheseeRawReader::Open(path, header, &r));
  EventStream chunk;
  bool eof = false, any = false;
  int64_t t_max = INT64_MIN;
  while (!eof) {
    chunk.Clear();
    EVTRACK_RETURN_IF_ERROR(r->ReadChunk(&chunk, nullptr, &eof));
    const int64_t* t = chunk.t_ns().data();
    for (size_t i = 0; i < chunk.size(); ++i) {
      if (t[i] < t_max) ++s.unsorted_events;
      t_max = std::max(t_max, t[i]);
    }
    if (!any && !chunk.empty()) {
      s.t_first_ns = *std::min_element(chunk.t_ns().begin(), chunk.t_ns().end());
      any = true;
    }
  }
  if (any) s.t_last_ns = t_max;
  s.stats = r->decoder().stats();
  s.trailing_bytes = r->trailing_bytes();
  *out = s;
  return Status::Ok();
}

Status OpenPropheseeRawSequence(const std::string& path, const DatasetConfig& config,
                                std::unique_ptr<Sequence>* out) {
  std::unique_ptr<RawSequence> seq(new RawSequence());
  seq->path_ = path;
  seq->name_ = path::Base(path);
  EVTRACK_RETURN_IF_ERROR(
      ReadPropheseeRawHeader(path, config.sensor_width, config.sensor_height, &seq->header_));
  EVTRACK_RETURN_IF_ERROR(ScanPropheseeRaw(path, seq->header_, &seq->summary_));
  bool calibrated = false;
  EVTRACK_RETURN_IF_ERROR(ConfigCalibration(config, &seq->rig_, &calibrated));
  const int w = seq->header_.width, h = seq->header_.height;
  if (calibrated) {
    if (seq->rig_.left.width != w || seq->rig_.left.height != h)
      return Status::Error(path + ": the calibration of " + config.file + " is for " +
                           std::to_string(seq->rig_.left.width) + " x " +
                           std::to_string(seq->rig_.left.height) + " pixels, the file's sensor is " +
                           std::to_string(w) + " x " + std::to_string(h));
    if (seq->rig_.has_right) {
      seq->rig_.has_right = false;
      EVTRACK_RETURN_IF_ERROR(seq->rig_.ComputeRectification());
    }
  } else {
    seq->rig_ = StereoRig();
    seq->rig_.left.width = seq->rig_.rectified.width = w;
    seq->rig_.left.height = seq->rig_.rectified.height = h;
    seq->rig_.has_right = false;
    seq->name_ += " (uncalibrated)";
  }
  if (!config.groundtruth_file.empty()) {
    EVTRACK_RETURN_IF_ERROR(ReadConfigGroundtruth(config, config.groundtruth_file, &seq->gt_));
    ApplyGroundtruthConfig(config, &seq->gt_);
  }
  *out = std::move(seq);
  return Status::Ok();
}

void RegisterPropheseeRawFormat() {
  RegisterSequenceFormat(
      "prophesee_raw", [](const std::string& path) { return IsPropheseeRawFile(path); },
      [](const std::string& path, const SequenceOpenOptions& opts, std::unique_ptr<Sequence>* out) {
        DatasetConfig config;
        EVTRACK_RETURN_IF_ERROR(LoadDatasetConfig(opts.dataset_config, &config));
        return OpenPropheseeRawSequence(path, config, out);
      });
}

}  // namespace evtrack
