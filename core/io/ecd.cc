#include "core/io/ecd.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/io/tum.h"
#include "core/time.h"

namespace evtrack {

namespace {

bool IsDir(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
bool IsFile(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
std::string Join(const std::string& dir, const std::string& name) {
  return dir.empty() || dir.back() == '/' ? dir + name : dir + "/" + name;
}

inline bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == ','; }

bool ParseUInt(const char* b, const char* e, uint32_t* v) {
  if (b == e || e - b > 9) return false;
  uint32_t x = 0;
  for (const char* p = b; p < e; ++p) {
    if (*p < '0' || *p > '9') return false;
    x = x * 10 + (*p - '0');
  }
  *v = x;
  return true;
}

// Splits [b, e) into at most `max` fields; returns the number found (max + 1 if more).
int SplitFields(const char* b, const char* e, const char** fb, const char** fe, int max) {
  int n = 0;
  const char* p = b;
  while (p < e) {
    while (p < e && IsSpace(*p)) ++p;
    if (p >= e) break;
    const char* s = p;
    while (p < e && !IsSpace(*p)) ++p;
    if (n == max) return max + 1;
    fb[n] = s;
    fe[n] = p;
    ++n;
  }
  return n;
}

// Buffered line reader over a file (1 MB blocks).
class LineReader {
 public:
  ~LineReader() {
    if (f_) std::fclose(f_);
  }
  Status Open(const std::string& path) {
    path_ = path;
    f_ = std::fopen(path.c_str(), "rb");
    if (!f_) return Status::Error(path + ": cannot open file");
    buf_.resize(1 << 20);
    return Status::Ok();
  }
  // Next line (without '\n') in [*b, *e); false at end of file.
  bool Next(const char** b, const char** e, Status* st) {
    for (;;) {
      const char* nl = static_cast<const char*>(std::memchr(buf_.data() + pos_, '\n', end_ - pos_));
      if (nl != nullptr) {
        *b = buf_.data() + pos_;
        *e = nl;
        pos_ = nl - buf_.data() + 1;
        ++line_;
        return true;
      }
      if (eof_) {
        if (pos_ < end_) {
          *b = buf_.data() + pos_;
          *e = buf_.data() + end_;
          pos_ = end_;
          ++line_;
          return true;
        }
        return false;
      }
      std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
      end_ -= pos_;
      pos_ = 0;
      if (end_ == buf_.size()) {
        *st = Status::Error(path_ + ":" + std::to_string(line_ + 1) + ": line longer than 1 MB");
        return false;
      }
      const size_t n = std::fread(buf_.data() + end_, 1, buf_.size() - end_, f_);
      if (n == 0) {
        if (std::ferror(f_)) {
          *st = Status::Error(path_ + ": read error");
          return false;
        }
        eof_ = true;
      }
      end_ += n;
    }
  }
  int64_t line() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  std::vector<char> buf_;
  size_t pos_ = 0, end_ = 0;
  bool eof_ = false;
  int64_t line_ = 0;
};

// Parses one event line; *skip = true for blank / comment lines.
Status ParseEventLine(const char* b, const char* e, const std::string& where, int width, int height,
                      Event* ev, bool* skip) {
  const char* fb[16];
  const char* fe[16];
  const int n = SplitFields(b, e, fb, fe, 15);
  *skip = n == 0 || *fb[0] == '#';
  if (*skip) return Status::Ok();
  if (n != 4)
    return Status::Error(where + "expected 4 fields 't x y p', got " +
                         (n > 15 ? std::string("more than 15") : std::to_string(n)));
  if (!ParseSecToNsFast(fb[0], fe[0], &ev->t_ns))
    return Status::Error(where + "bad timestamp '" + std::string(fb[0], fe[0]) + "'");
  uint32_t x, y, p;
  if (!ParseUInt(fb[1], fe[1], &x) || !ParseUInt(fb[2], fe[2], &y))
    return Status::Error(where + "x and y must be non-negative integers, got '" + std::string(fb[1], fe[1]) +
                         "' '" + std::string(fb[2], fe[2]) + "'");
  if (static_cast<int64_t>(x) >= width || static_cast<int64_t>(y) >= height)
    return Status::Error(where + "event at (x " + std::to_string(x) + ", y " + std::to_string(y) +
                         ") is outside the " + std::to_string(width) + " x " + std::to_string(height) +
                         " sensor");
  if (!ParseUInt(fb[3], fe[3], &p) || p > 1)
    return Status::Error(where + "polarity must be 0 or 1, got '" + std::string(fb[3], fe[3]) + "'");
  ev->x = static_cast<uint16_t>(x);
  ev->y = static_cast<uint16_t>(y);
  ev->polarity = static_cast<uint8_t>(p);
  return Status::Ok();
}

class EcdEventSource : public EventSource {
 public:
  EcdEventSource(int width, int height) : width_(width), height_(height) {}
  Status Open(const std::string& path) { return lines_.Open(path); }

  Status ReadUntil(int64_t t_end_ns, EventStream* out) override {
    if (has_pending_) {
      if (pending_.t_ns >= t_end_ns) return Status::Ok();
      out->Append(pending_);
      has_pending_ = false;
    }
    const char *b, *e;
    Status st;
    while (lines_.Next(&b, &e, &st)) {
      Event ev;
      bool skip;
      Status s = ParseEventLine(b, e, "", width_, height_, &ev, &skip);
      if (!s.ok())
        return Status::Error(lines_.path() + ":" + std::to_string(lines_.line()) + ": " + s.message());
      if (skip) continue;
      if (ev.t_ns < last_t_)
        return Status::Error(lines_.path() + ":" + std::to_string(lines_.line()) + ": timestamp " +
                             FormatSec9(ev.t_ns) + " is before the previous event's " + FormatSec9(last_t_));
      last_t_ = ev.t_ns;
      if (ev.t_ns >= t_end_ns) {
        pending_ = ev;
        has_pending_ = true;
        return Status::Ok();
      }
      out->Append(ev);
    }
    if (!st.ok()) return st;
    done_ = true;
    return Status::Ok();
  }
  bool Done() const override { return done_ && !has_pending_; }
  Status PeekNextTime(bool* has, int64_t* t_ns) override {
    if (!has_pending_ && !done_) {
      EventStream none;
      EVTRACK_RETURN_IF_ERROR(ReadUntil(INT64_MIN, &none));  // parks the next event in pending_
    }
    *has = has_pending_;
    if (has_pending_) *t_ns = pending_.t_ns;
    return Status::Ok();
  }

 private:
  LineReader lines_;
  int width_, height_;
  Event pending_;
  bool has_pending_ = false, done_ = false;
  int64_t last_t_ = INT64_MIN;
};

// First and last event stamps (the last from the file's tail).
Status EventTimeRange(const std::string& path, int width, int height, int64_t* t0, int64_t* t1, bool* empty) {
  *empty = true;
  LineReader lines;
  EVTRACK_RETURN_IF_ERROR(lines.Open(path));
  const char *b, *e;
  Status st;
  while (lines.Next(&b, &e, &st)) {
    Event ev;
    bool skip;
    Status s = ParseEventLine(b, e, "", width, height, &ev, &skip);
    if (!s.ok()) return Status::Error(path + ":" + std::to_string(lines.line()) + ": " + s.message());
    if (skip) continue;
    *t0 = ev.t_ns;
    *empty = false;
    break;
  }
  EVTRACK_RETURN_IF_ERROR(st);
  if (*empty) return Status::Ok();
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status::Error(path + ": cannot open file");
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  const long start = std::max(0L, size - 4096);
  std::fseek(f, start, SEEK_SET);
  std::vector<char> tail(size - start);
  const size_t n = std::fread(tail.data(), 1, tail.size(), f);
  std::fclose(f);
  tail.resize(n);
  // Last non-empty line.
  size_t end = tail.size();
  while (end > 0 && (tail[end - 1] == '\n' || tail[end - 1] == '\r' || tail[end - 1] == ' ')) --end;
  size_t begin = end;
  while (begin > 0 && tail[begin - 1] != '\n') --begin;
  if (begin == 0 && start > 0) return Status::Error(path + ": last line longer than 4 KB");
  Event ev;
  bool skip;
  Status s = ParseEventLine(tail.data() + begin, tail.data() + end, "", width, height, &ev, &skip);
  if (!s.ok()) return Status::Error(path + ": last line: " + s.message());
  *t1 = skip ? *t0 : ev.t_ns;
  return Status::Ok();
}

class EcdSequence : public Sequence {
 public:
  std::string name() const override { return name_; }
  std::string format() const override { return "ecd"; }
  std::string path() const override { return dir_; }
  const StereoRig& rig() const override { return rig_; }
  int64_t t_begin_ns() const override { return t0_; }
  int64_t t_end_ns() const override { return t1_; }
  const Trajectory* groundtruth() const override { return gt_.empty() ? nullptr : &gt_; }
  Status OpenEvents(CameraSide side, std::unique_ptr<EventSource>* out) const override {
    if (side == CameraSide::kRight)
      return Status::Error(dir_ + ": Event Camera Dataset sequences are monocular: there is no right camera");
    return OpenEcdEventSource(events_, rig_.left.width, rig_.left.height, out);
  }
  bool KnownEventCounts(CameraSide side, EventCounts* c) const override {
    if (side != CameraSide::kRight) return false;
    *c = EventCounts();
    return true;
  }

  std::string dir_, name_, events_;
  StereoRig rig_;
  Trajectory gt_;
  int64_t t0_ = 0, t1_ = 0;
};

}  // namespace

bool ParseSecToNsFast(const char* b, const char* e, int64_t* t_ns) {
  for (const char* p = b; p < e; ++p)
    if (*p == 'e' || *p == 'E') return ParseSecToNs(std::string(b, e), t_ns);
  const char* p = b;
  bool neg = false;
  if (p < e && (*p == '+' || *p == '-')) neg = *p++ == '-';
  uint64_t whole = 0, frac = 0;
  int wd = 0, fd = 0;
  bool round_up = false;
  while (p < e && *p >= '0' && *p <= '9') {
    if (whole > 9000000000ULL) return false;
    whole = whole * 10 + (*p++ - '0');
    ++wd;
  }
  if (p < e && *p == '.') {
    ++p;
    while (p < e && *p >= '0' && *p <= '9') {
      if (fd < 9)
        frac = frac * 10 + (*p - '0');
      else if (fd == 9)
        round_up = *p >= '5';
      ++fd;
      ++p;
    }
  }
  if (p != e || (wd == 0 && fd == 0)) return false;
  for (int d = fd; d < 9; ++d) frac *= 10;
  const int64_t v = static_cast<int64_t>(whole * 1000000000ULL + frac + (round_up ? 1 : 0));
  *t_ns = neg ? -v : v;
  return true;
}

bool IsEcdFolder(const std::string& path) { return IsDir(path) && IsFile(Join(path, "events.txt")); }

Status ReadEcdCalib(const std::string& path, int width, int height, PinholeCamera* cam) {
  std::ifstream f(path);
  if (!f) return Status::Error(path + ": cannot open file");
  std::string line;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> v;
    std::string tok;
    while (ss >> tok) {
      char* end = nullptr;
      const double d = std::strtod(tok.c_str(), &end);
      if (end != tok.c_str() + tok.size() || !std::isfinite(d))
        return Status::Error(path + ":" + std::to_string(line_no) + ": '" + tok + "' is not a number");
      v.push_back(d);
    }
    if (v.size() != 9 && v.size() != 4)
      return Status::Error(path + ":" + std::to_string(line_no) +
                           ": expected 9 numbers 'fx fy cx cy k1 k2 p1 p2 k3', got " +
                           std::to_string(v.size()));
    PinholeCamera c;
    c.width = width;
    c.height = height;
    c.fx = v[0];
    c.fy = v[1];
    c.cx = v[2];
    c.cy = v[3];
    if (v.size() == 9) {
      c.distortion = DistortionModel::kRadTan;
      c.coeffs.assign(v.begin() + 4, v.end());
    }
    const Status s = c.Check();
    if (!s.ok()) return Status::Error(path + ":" + std::to_string(line_no) + ": " + s.message());
    *cam = c;
    return Status::Ok();
  }
  return Status::Error(path + ": no calibration line");
}

Status OpenEcdEventSource(const std::string& events_txt, int width, int height,
                          std::unique_ptr<EventSource>* out) {
  std::unique_ptr<EcdEventSource> src(new EcdEventSource(width, height));
  EVTRACK_RETURN_IF_ERROR(src->Open(events_txt));
  *out = std::move(src);
  return Status::Ok();
}

Status OpenEcdSequence(const std::string& dir, const DatasetConfig& config, std::unique_ptr<Sequence>* out) {
  std::unique_ptr<EcdSequence> seq(new EcdSequence());
  seq->dir_ = dir;
  seq->events_ = Join(dir, "events.txt");
  std::string base = dir;
  while (!base.empty() && base.back() == '/') base.pop_back();
  seq->name_ = base.substr(base.rfind('/') == std::string::npos ? 0 : base.rfind('/') + 1);
  const int w = config.sensor_width > 0 ? config.sensor_width : 240;
  const int h = config.sensor_height > 0 ? config.sensor_height : 180;
  bool calibrated = false;
  EVTRACK_RETURN_IF_ERROR(ConfigCalibration(config, &seq->rig_, &calibrated));
  if (!calibrated) {
    const std::string calib = Join(dir, "calib.txt");
    seq->rig_ = StereoRig();
    seq->rig_.has_right = false;
    if (IsFile(calib)) {
      EVTRACK_RETURN_IF_ERROR(ReadEcdCalib(calib, w, h, &seq->rig_.left));
      const Status s = seq->rig_.ComputeRectification();
      if (!s.ok()) return Status::Error(calib + ": " + s.message());
    } else {
      seq->rig_.left.width = seq->rig_.rectified.width = w;
      seq->rig_.left.height = seq->rig_.rectified.height = h;
      seq->name_ += " (uncalibrated: no calib.txt)";
    }
  }
  seq->rig_.has_right = false;
  bool empty = true;
  EVTRACK_RETURN_IF_ERROR(EventTimeRange(seq->events_, seq->rig_.left.width, seq->rig_.left.height, &seq->t0_,
                                         &seq->t1_, &empty));
  const std::string gt =
      !config.groundtruth_file.empty() ? config.groundtruth_file : Join(dir, "groundtruth.txt");
  if (IsFile(gt)) {
    // The folder's own groundtruth.txt is in seconds and sorted; a config's
    // file takes the config's stamp unit.
    EVTRACK_RETURN_IF_ERROR(config.groundtruth_file.empty() ? ReadTum(gt, &seq->gt_)
                                                            : ReadConfigGroundtruth(config, gt, &seq->gt_));
    ApplyGroundtruthConfig(config, &seq->gt_);
  }
  if (empty && !seq->gt_.empty()) {
    seq->t0_ = seq->gt_.t_begin_ns();
    seq->t1_ = seq->gt_.t_end_ns();
  }
  *out = std::move(seq);
  return Status::Ok();
}

void RegisterEcdFormat() {
  RegisterSequenceFormat(
      "ecd", [](const std::string& path) { return IsEcdFolder(path); },
      [](const std::string& path, const SequenceOpenOptions& opts, std::unique_ptr<Sequence>* out) {
        DatasetConfig config;
        EVTRACK_RETURN_IF_ERROR(LoadDatasetConfig(opts.dataset_config, &config));
        return OpenEcdSequence(path, config, out);
      });
}

}  // namespace evtrack
