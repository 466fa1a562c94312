#include "core/io/aedat4.h"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <regex>

#include "core/io/path_util.h"
#include "core/io/tum.h"

namespace evtrack {

namespace {

constexpr char kMagic[] = "#!AER-DAT4.0\r\n";
constexpr size_t kMagicSize = 14;
constexpr size_t kMaxPacketBytes = size_t{1} << 30;

uint32_t U32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
uint16_t U16(const uint8_t* p) {
  uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}

// Bounds-checked FlatBuffer table access (little endian, as FlatBuffers are).
struct FbTable {
  const uint8_t* buf = nullptr;
  size_t size = 0;
  size_t table = 0;   // table start
  size_t vtable = 0;  // vtable start
  uint16_t vt_size = 0;
  // Offset of field k inside the table (0 = absent).
  uint16_t Field(int k) const {
    const size_t at = 4 + 2 * static_cast<size_t>(k);
    return at + 2 <= vt_size ? U16(buf + vtable + at) : 0;
  }
};

Status FbRoot(const uint8_t* buf, size_t size, size_t base, const std::string& where, FbTable* t) {
  if (base + 4 > size)
    return Status::Error(where + ": FlatBuffer of " + std::to_string(size) + " bytes has no root");
  t->buf = buf;
  t->size = size;
  t->table = base + U32(buf + base);
  if (t->table + 4 > size)
    return Status::Error(where + ": root table offset " + std::to_string(t->table) + " past the end (" +
                         std::to_string(size) + " bytes)");
  int32_t soff;
  std::memcpy(&soff, buf + t->table, 4);
  const int64_t vt = static_cast<int64_t>(t->table) - soff;
  if (vt < 0 || static_cast<size_t>(vt) + 4 > size)
    return Status::Error(where + ": vtable offset at byte " + std::to_string(t->table) +
                         " points outside the buffer");
  t->vtable = static_cast<size_t>(vt);
  t->vt_size = U16(buf + t->vtable);
  const uint16_t table_size = U16(buf + t->vtable + 2);
  if (t->vt_size < 4 || t->vtable + t->vt_size > size || t->table + table_size > size)
    return Status::Error(where + ": vtable at byte " + std::to_string(t->vtable) + " is damaged");
  return Status::Ok();
}

// Field k as an offset to something (uoffset): the absolute position.
Status FbOffsetField(const FbTable& t, int k, const std::string& where, size_t* pos, bool* present) {
  const uint16_t f = t.Field(k);
  *present = f != 0;
  if (!f) return Status::Ok();
  const size_t at = t.table + f;
  if (at + 4 > t.size)
    return Status::Error(where + ": field " + std::to_string(k) + " at byte " + std::to_string(at) +
                         " past the end");
  *pos = at + U32(t.buf + at);
  if (*pos + 4 > t.size)
    return Status::Error(where + ": field " + std::to_string(k) + " at byte " + std::to_string(at) +
                         " points past the end of the buffer");
  return Status::Ok();
}

class AedatFile {
 public:
  ~AedatFile() {
    if (f_) std::fclose(f_);
  }
  Status Open(const std::string& path) {
    path_ = path;
    f_ = std::fopen(path.c_str(), "rb");
    if (!f_) return Status::Error(path + ": cannot open file");
    return Status::Ok();
  }
  Status ReadAt(uint64_t pos, size_t n, void* out, const std::string& what) {
    if (std::fseek(f_, static_cast<long>(pos), SEEK_SET) != 0 || std::fread(out, 1, n, f_) != n)
      return Status::Error(path_ + ": truncated " + what + " at byte " + std::to_string(pos));
    return Status::Ok();
  }
  std::FILE* f_ = nullptr;
  std::string path_;
};

std::string XmlAttr(const std::string& xml, const std::string& key) {
  const std::regex re("<attr key=\"" + key + "\" type=\"[a-z]+\">([^<]*)</attr>");
  std::smatch m;
  return std::regex_search(xml, m, re) ? m[1].str() : "";
}

Status ParseInfoNode(const std::string& xml, const std::string& path, std::vector<Aedat4Stream>* streams) {
  // Stream nodes: <node name="ID" path=".../outInfo/ID/">.
  const std::regex node_re("<node name=\"(\\d+)\" path=\"[^\"]*/outInfo/\\d+/\">");
  std::vector<std::pair<size_t, int>> starts;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), node_re); it != std::sregex_iterator(); ++it)
    starts.emplace_back(static_cast<size_t>(it->position()), std::stoi((*it)[1].str()));
  if (starts.empty())
    return Status::Error(
        path + ": the IO header's infoNode names no stream (no <node name=\"N\" path=\".../outInfo/N/\">)");
  for (size_t i = 0; i < starts.size(); ++i) {
    const size_t end = i + 1 < starts.size() ? starts[i + 1].first : xml.size();
    const std::string body = xml.substr(starts[i].first, end - starts[i].first);
    Aedat4Stream s;
    s.id = starts[i].second;
    s.type = XmlAttr(body, "typeIdentifier");
    s.name = XmlAttr(body, "originalOutputName");
    const std::string w = XmlAttr(body, "sizeX"), h = XmlAttr(body, "sizeY");
    if (!w.empty()) s.width = std::atoi(w.c_str());
    if (!h.empty()) s.height = std::atoi(h.c_str());
    if (s.type.empty())
      return Status::Error(path + ": infoNode stream " + std::to_string(s.id) + " has no typeIdentifier");
    streams->push_back(s);
  }
  return Status::Ok();
}

Aedat4Stream* FindStream(std::vector<Aedat4Stream>* streams, int id) {
  for (Aedat4Stream& s : *streams)
    if (s.id == id) return &s;
  return nullptr;
}

// Reads, decompresses and decodes the EVTS packet at `pos`.
Status ReadEventPacket(AedatFile* f, const Aedat4Header& h, uint64_t pos, std::vector<uint8_t>* raw,
                       std::vector<uint8_t>* plain, EventStream* out) {
  uint8_t hdr[8];
  EVTRACK_RETURN_IF_ERROR(f->ReadAt(pos, 8, hdr, "packet header"));
  const uint32_t size = U32(hdr + 4);
  raw->resize(size);
  EVTRACK_RETURN_IF_ERROR(f->ReadAt(pos + 8, size, raw->data(), "packet"));
  const std::string where = f->path_ + ": packet at byte " + std::to_string(pos);
  EVTRACK_RETURN_IF_ERROR(DecompressAedat4(h.compression, raw->data(), raw->size(), where, plain));
  return DecodeAedat4EventPacket(plain->data(), plain->size(), where, out);
}

class Aedat4EventSource : public EventSource {
 public:
  Aedat4EventSource(const Aedat4Header& h, int stream, int width, int height)
      : header_(h), stream_(stream), width_(width), height_(height), pos_(h.packets_offset) {}
  Status Open(const std::string& path) { return file_.Open(path); }

  Status ReadUntil(int64_t t_end_ns, EventStream* out) override {
    while (!eof_ && (head_ == pending_.size() || pending_.t_back_ns() < t_end_ns)) {
      // Everything pending is below t_end_ns: drop what was delivered, so
      // pending_ holds about one packet beyond the slice (bounded memory).
      if (head_ == pending_.size()) {
        pending_.Clear();
      } else if (head_ > 0) {
        pending_.KeepLatest(pending_.size() - head_);
      }
      head_ = 0;
      EVTRACK_RETURN_IF_ERROR(NextPacket());
    }
    const auto& t = pending_.t_ns();
    const size_t k = std::lower_bound(t.begin() + head_, t.end(), t_end_ns) - t.begin();
    if (k > head_) out->Append(pending_.SliceIndex(head_, k));
    head_ = k;
    return Status::Ok();
  }
  bool Done() const override { return eof_ && head_ == pending_.size(); }
  Status PeekNextTime(bool* has, int64_t* t_ns) override {
    while (!eof_ && head_ == pending_.size()) EVTRACK_RETURN_IF_ERROR(NextPacket());
    *has = head_ < pending_.size();
    if (*has) *t_ns = pending_.t_ns()[head_];
    return Status::Ok();
  }

 private:
  Status NextPacket() {
    while (pos_ + 8 <= header_.packets_end) {
      uint8_t hdr[8];
      EVTRACK_RETURN_IF_ERROR(file_.ReadAt(pos_, 8, hdr, "packet header"));
      int32_t id;
      std::memcpy(&id, hdr, 4);
      const uint64_t at = pos_;
      pos_ += 8 + U32(hdr + 4);
      if (id != stream_) continue;
      const size_t n0 = pending_.size();
      EVTRACK_RETURN_IF_ERROR(ReadEventPacket(&file_, header_, at, &raw_, &plain_, &pending_));
      const int64_t* t = pending_.t_ns().data();
      const uint16_t* x = pending_.x().data();
      const uint16_t* y = pending_.y().data();
      for (size_t i = n0; i < pending_.size(); ++i) {
        if (t[i] >= last_t_ && x[i] < width_ && y[i] < height_) {
          last_t_ = t[i];
          continue;
        }
        const std::string where =
            file_.path_ + ": packet at byte " + std::to_string(at) + ", event " + std::to_string(i - n0);
        if (t[i] < last_t_) {
          pending_.Truncate(n0);
          return Status::Error(where + ": timestamp " + std::to_string(t[i] / 1000) +
                               " us goes back in time (previous " + std::to_string(last_t_ / 1000) + " us)");
        }
        if (x[i] >= width_ || y[i] >= height_) {
          const std::string msg = where + ": pixel (" + std::to_string(x[i]) + ", " + std::to_string(y[i]) +
                                  ") outside the " + std::to_string(width_) + " x " +
                                  std::to_string(height_) + " sensor";
          pending_.Truncate(n0);
          return Status::Error(msg);
        }
        last_t_ = t[i];
      }
      return Status::Ok();
    }
    eof_ = true;
    return Status::Ok();
  }

  AedatFile file_;
  Aedat4Header header_;
  int stream_, width_, height_;
  uint64_t pos_;
  bool eof_ = false;
  EventStream pending_;
  size_t head_ = 0;
  int64_t last_t_ = INT64_MIN;
  std::vector<uint8_t> raw_, plain_;
};

class Aedat4Sequence : public Sequence {
 public:
  std::string name() const override { return name_; }
  std::string format() const override { return "aedat4"; }
  std::string path() const override { return path_; }
  const StereoRig& rig() const override { return rig_; }
  bool has_right() const override { return right_ >= 0 && rig_.has_right; }
  int64_t t_begin_ns() const override { return t0_; }
  int64_t t_end_ns() const override { return t1_; }
  const Trajectory* groundtruth() const override { return gt_.empty() ? nullptr : &gt_; }
  Status OpenEvents(CameraSide side, std::unique_ptr<EventSource>* out) const override {
    if (side == CameraSide::kRight && !has_right())
      return Status::Error(path_ + ": one event stream only (monocular)");
    const PinholeCamera& c = rig_.raw(side);
    std::unique_ptr<Aedat4EventSource> s(
        new Aedat4EventSource(header_, side == CameraSide::kLeft ? left_ : right_, c.width, c.height));
    EVTRACK_RETURN_IF_ERROR(s->Open(path_));
    *out = std::move(s);
    return Status::Ok();
  }
  std::vector<TopicInfo> topics() const override {
    std::vector<TopicInfo> t;
    for (const Aedat4Stream& s : header_.streams)
      t.push_back({"stream " + std::to_string(s.id) + (s.name.empty() ? "" : " (" + s.name + ")"), s.type,
                   s.packets});
    return t;
  }

  std::string path_, name_;
  Aedat4Header header_;
  int left_ = -1, right_ = -1;
  StereoRig rig_;
  Trajectory gt_;
  int64_t t0_ = 0, t1_ = 0;
};

}  // namespace

Status DecompressAedat4(int compression, const uint8_t* data, size_t size, const std::string& where,
                        std::vector<uint8_t>* out) {
  if (compression == 0) {
    out->assign(data, data + size);
    return Status::Ok();
  }
  if (compression == 1 || compression == 2) {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
      return Status::Error(where + ": cannot create an LZ4 context");
    out->resize(std::max<size_t>(size * 4, 4096));
    size_t in_at = 0, out_at = 0;
    Status st;
    for (;;) {
      if (out_at == out->size()) {
        if (out->size() >= kMaxPacketBytes) {
          st = Status::Error(where + ": LZ4 packet inflates beyond " + std::to_string(kMaxPacketBytes) +
                             " bytes");
          break;
        }
        out->resize(std::min(kMaxPacketBytes, out->size() * 2));
      }
      size_t dst = out->size() - out_at, src = size - in_at;
      const size_t r = LZ4F_decompress(ctx, out->data() + out_at, &dst, data + in_at, &src, nullptr);
      if (LZ4F_isError(r)) {
        st = Status::Error(where + ": LZ4 frame is damaged (" + LZ4F_getErrorName(r) + ") at byte " +
                           std::to_string(in_at + src) + " of the packet");
        break;
      }
      in_at += src;
      out_at += dst;
      if (r == 0) break;  // frame complete
      if (in_at == size && dst == 0) {
        st = Status::Error(where + ": LZ4 frame is truncated (" + std::to_string(size) + " bytes)");
        break;
      }
    }
    LZ4F_freeDecompressionContext(ctx);
    out->resize(out_at);
    return st;
  }
  if (compression == 3 || compression == 4) {
    const unsigned long long n = ZSTD_getFrameContentSize(data, size);
    if (n == ZSTD_CONTENTSIZE_ERROR) return Status::Error(where + ": not a zstd frame");
    if (n != ZSTD_CONTENTSIZE_UNKNOWN && n > kMaxPacketBytes)
      return Status::Error(where + ": zstd packet claims " + std::to_string(n) + " bytes");
    // zstd stores at most 128 KiB per 4-byte (RLE) block: a frame claiming
    // more is damaged (and zstd would allocate a window of the claimed size).
    if (n != ZSTD_CONTENTSIZE_UNKNOWN && n > uint64_t{size} * 32768)
      return Status::Error(where + ": zstd frame of " + std::to_string(size) + " bytes claims " +
                           std::to_string(n) + " bytes of content (damaged frame header)");
    // The declared size is allocated at once only when the frame could
    // plausibly hold it; a larger claim (a damaged header) is decompressed
    // by the streaming path, whose buffer grows with the real output.
    if (n != ZSTD_CONTENTSIZE_UNKNOWN && n <= std::max<uint64_t>(uint64_t{size} * 64, 1 << 20)) {
      out->resize(n);
      const size_t r = ZSTD_decompress(out->data(), out->size(), data, size);
      if (ZSTD_isError(r))
        return Status::Error(where + ": zstd frame is damaged (" + ZSTD_getErrorName(r) + ")");
      out->resize(r);
      return Status::Ok();
    }
    ZSTD_DStream* ds = ZSTD_createDStream();
    ZSTD_initDStream(ds);
    out->resize(std::max<size_t>(size * 4, 4096));
    ZSTD_inBuffer in = {data, size, 0};
    ZSTD_outBuffer o = {out->data(), out->size(), 0};
    Status st;
    for (;;) {
      const size_t r = ZSTD_decompressStream(ds, &o, &in);
      if (ZSTD_isError(r)) {
        st = Status::Error(where + ": zstd frame is damaged (" + ZSTD_getErrorName(r) + ")");
        break;
      }
      if (r == 0) break;
      if (o.pos == o.size) {
        if (out->size() >= kMaxPacketBytes) {
          st = Status::Error(where + ": zstd packet inflates beyond " + std::to_string(kMaxPacketBytes) +
                             " bytes");
          break;
        }
        out->resize(std::min(kMaxPacketBytes, out->size() * 2));
        o.dst = out->data();
        o.size = out->size();
      } else if (in.pos == in.size) {
        st = Status::Error(where + ": zstd frame is truncated");
        break;
      }
    }
    ZSTD_freeDStream(ds);
    out->resize(o.pos);
    return st;
  }
  return Status::Error(where + ": unknown compression " + std::to_string(compression));
}

Status DecodeAedat4EventPacket(const uint8_t* d, size_t size, const std::string& where, EventStream* out) {
  if (size < 8)
    return Status::Error(where + ": EventPacket of " + std::to_string(size) + " bytes is too short");
  const uint32_t prefixed = U32(d);
  if (prefixed + 4 > size)
    return Status::Error(where + ": size prefix " + std::to_string(prefixed) + " is past the end of the " +
                         std::to_string(size) + "-byte packet");
  if (size >= 12 && std::memcmp(d + 8, "EVTS", 4) != 0)
    return Status::Error(where + ": not an EventPacket (identifier '" +
                         std::string(reinterpret_cast<const char*>(d + 8), 4) +
                         "' at byte 8, expected 'EVTS')");
  FbTable t;
  EVTRACK_RETURN_IF_ERROR(FbRoot(d, prefixed + 4, 4, where, &t));
  size_t vec = 0;
  bool present = false;
  EVTRACK_RETURN_IF_ERROR(FbOffsetField(t, 0, where, &vec, &present));
  if (!present) return Status::Ok();  // an empty packet
  const uint32_t n = U32(d + vec);
  const size_t first = vec + 4;
  if (n > (t.size - first) / 16)
    return Status::Error(where + ": " + std::to_string(n) + " events at byte " + std::to_string(first) +
                         " run past the end of the " + std::to_string(t.size) + "-byte packet");
  // Decoded into a structure of arrays, then appended at once.
  thread_local std::vector<uint16_t> xs, ys;
  thread_local std::vector<int64_t> ts_ns;
  thread_local std::vector<uint8_t> ps;
  xs.resize(n);
  ys.resize(n);
  ts_ns.resize(n);
  ps.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    const uint8_t* e = d + first + 16 * static_cast<size_t>(i);
    int64_t ts;
    int16_t x, y;
    std::memcpy(&ts, e, 8);
    std::memcpy(&x, e + 8, 2);
    std::memcpy(&y, e + 10, 2);
    if (x < 0 || y < 0 || ts < -9200000000000000LL || ts > 9200000000000000LL)
      return Status::Error(where + ": event " + std::to_string(i) + " at byte " +
                           std::to_string(first + 16 * size_t{i}) + ": x " + std::to_string(x) + ", y " +
                           std::to_string(y) + ", t " + std::to_string(ts) + " us is out of range");
    xs[i] = static_cast<uint16_t>(x);
    ys[i] = static_cast<uint16_t>(y);
    ts_ns[i] = ts * 1000;
    ps[i] = e[12] ? 1 : 0;
  }
  EventView v;
  v.x = xs.data();
  v.y = ys.data();
  v.t_ns = ts_ns.data();
  v.polarity = ps.data();
  v.size = n;
  out->Append(v);
  return Status::Ok();
}

bool IsAedat4File(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char b[kMagicSize];
  const bool ok = std::fread(b, 1, kMagicSize, f) == kMagicSize && std::memcmp(b, kMagic, kMagicSize) == 0;
  std::fclose(f);
  return ok;
}

Status ReadAedat4Header(const std::string& path, Aedat4Header* out) {
  AedatFile f;
  EVTRACK_RETURN_IF_ERROR(f.Open(path));
  std::fseek(f.f_, 0, SEEK_END);
  const uint64_t file_size = static_cast<uint64_t>(std::ftell(f.f_));
  char magic[kMagicSize];
  EVTRACK_RETURN_IF_ERROR(f.ReadAt(0, kMagicSize, magic, "magic"));
  if (std::memcmp(magic, kMagic, kMagicSize) != 0)
    return Status::Error(path + ": not an AEDAT 4.0 file (no '#!AER-DAT4.0' at byte 0)");
  uint8_t len4[4];
  EVTRACK_RETURN_IF_ERROR(f.ReadAt(kMagicSize, 4, len4, "IO header length"));
  const uint32_t len = U32(len4);
  if (kMagicSize + 4 + uint64_t{len} > file_size)
    return Status::Error(path + ": IO header of " + std::to_string(len) +
                         " bytes at byte 18 runs past the end (" + std::to_string(file_size) +
                         " bytes): file truncated");
  std::vector<uint8_t> io(len);
  EVTRACK_RETURN_IF_ERROR(f.ReadAt(kMagicSize + 4, len, io.data(), "IO header"));
  Aedat4Header h;
  const std::string where = path + ": IO header (at byte 18)";
  FbTable t;
  EVTRACK_RETURN_IF_ERROR(FbRoot(io.data(), io.size(), 0, where, &t));
  if (uint16_t fo = t.Field(0)) {
    if (t.table + fo + 4 > io.size()) return Status::Error(where + ": compression field past the end");
    std::memcpy(&h.compression, io.data() + t.table + fo, 4);
  }
  if (uint16_t fo = t.Field(1)) {
    if (t.table + fo + 8 > io.size()) return Status::Error(where + ": dataTablePosition field past the end");
    std::memcpy(&h.data_table_position, io.data() + t.table + fo, 8);
  }
  size_t s = 0;
  bool present = false;
  EVTRACK_RETURN_IF_ERROR(FbOffsetField(t, 2, where, &s, &present));
  if (!present) return Status::Error(where + ": no infoNode (the XML that names the streams)");
  const uint32_t sl = U32(io.data() + s);
  if (s + 4 + sl > io.size())
    return Status::Error(where + ": infoNode string runs past the end of the header");
  h.info_xml.assign(reinterpret_cast<const char*>(io.data() + s + 4), sl);
  if (h.compression < 0 || h.compression > 4)
    return Status::Error(where + ": unknown compression " + std::to_string(h.compression) +
                         " (0 none, 1/2 LZ4, 3/4 zstd)");
  EVTRACK_RETURN_IF_ERROR(ParseInfoNode(h.info_xml, path, &h.streams));
  h.packets_offset = kMagicSize + 4 + len;
  h.packets_end = h.data_table_position > 0 && static_cast<uint64_t>(h.data_table_position) <= file_size
                      ? static_cast<uint64_t>(h.data_table_position)
                      : file_size;
  // Walk the packet headers.
  for (uint64_t pos = h.packets_offset; pos < h.packets_end;) {
    if (pos + 8 > h.packets_end)
      return Status::Error(path + ": truncated packet header at byte " + std::to_string(pos) + " (" +
                           std::to_string(h.packets_end - pos) + " bytes left)");
    uint8_t hdr[8];
    EVTRACK_RETURN_IF_ERROR(f.ReadAt(pos, 8, hdr, "packet header"));
    int32_t id, size;
    std::memcpy(&id, hdr, 4);
    std::memcpy(&size, hdr + 4, 4);
    if (size < 0 || pos + 8 + static_cast<uint64_t>(size) > h.packets_end)
      return Status::Error(path + ": packet at byte " + std::to_string(pos) + " (stream " +
                           std::to_string(id) + "): size " + std::to_string(size) +
                           " goes past the end of the data (byte " + std::to_string(h.packets_end) + ")");
    Aedat4Stream* st = FindStream(&h.streams, id);
    if (!st)
      return Status::Error(path + ": packet at byte " + std::to_string(pos) + " belongs to stream " +
                           std::to_string(id) + ", which the IO header does not name");
    if (st->packets++ == 0) st->first_packet_offset = pos;
    st->last_packet_offset = pos;
    pos += 8 + static_cast<uint64_t>(size);
  }
  *out = std::move(h);
  return Status::Ok();
}

Status OpenAedat4Sequence(const std::string& path, const DatasetConfig& config,
                          std::unique_ptr<Sequence>* out) {
  std::unique_ptr<Aedat4Sequence> seq(new Aedat4Sequence());
  seq->path_ = path;
  seq->name_ = path::Base(path);
  EVTRACK_RETURN_IF_ERROR(ReadAedat4Header(path, &seq->header_));
  std::vector<const Aedat4Stream*> evts;
  for (const Aedat4Stream& s : seq->header_.streams)
    if (s.type == "EVTS") evts.push_back(&s);
  if (evts.empty()) return Status::Error(path + ": no event stream (typeIdentifier EVTS) in the IO header");
  for (const Aedat4Stream* s : evts)
    if (s->width <= 0 || s->height <= 0)
      return Status::Error(path + ": event stream " + std::to_string(s->id) +
                           " has no sizeX / sizeY in the IO header");
  seq->left_ = evts[0]->id;
  seq->right_ = evts.size() > 1 ? evts[1]->id : -1;
  // Time range: first and last event packets.
  AedatFile f;
  EVTRACK_RETURN_IF_ERROR(f.Open(path));
  std::vector<uint8_t> raw, plain;
  bool any = false;
  for (const Aedat4Stream* s : evts) {
    if (s->packets == 0) continue;
    EventStream first, last;
    EVTRACK_RETURN_IF_ERROR(ReadEventPacket(&f, seq->header_, s->first_packet_offset, &raw, &plain, &first));
    EVTRACK_RETURN_IF_ERROR(ReadEventPacket(&f, seq->header_, s->last_packet_offset, &raw, &plain, &last));
    if (first.empty() || last.empty()) continue;
    seq->t0_ = any ? std::min(seq->t0_, first.t_front_ns()) : first.t_front_ns();
    seq->t1_ = any ? std::max(seq->t1_, last.t_back_ns()) : last.t_back_ns();
    any = true;
  }
  bool calibrated = false;
  EVTRACK_RETURN_IF_ERROR(ConfigCalibration(config, &seq->rig_, &calibrated));
  if (!calibrated) {
    seq->rig_ = StereoRig();
    seq->rig_.left.width = seq->rig_.rectified.width = evts[0]->width;
    seq->rig_.left.height = seq->rig_.rectified.height = evts[0]->height;
    if (evts.size() > 1) seq->rig_.right.width = evts[1]->width, seq->rig_.right.height = evts[1]->height;
    seq->name_ += " (uncalibrated)";
  }
  if (seq->right_ < 0) seq->rig_.has_right = false;
  if (!config.groundtruth_file.empty()) {
    EVTRACK_RETURN_IF_ERROR(ReadConfigGroundtruth(config, config.groundtruth_file, &seq->gt_));
    ApplyGroundtruthConfig(config, &seq->gt_);
  }
  *out = std::move(seq);
  return Status::Ok();
}

namespace {
void Put16(std::vector<uint8_t>* o, uint16_t v) {
  o->insert(o->end(), reinterpret_cast<uint8_t*>(&v), reinterpret_cast<uint8_t*>(&v) + 2);
}
void Put32(std::vector<uint8_t>* o, uint32_t v) {
  o->insert(o->end(), reinterpret_cast<uint8_t*>(&v), reinterpret_cast<uint8_t*>(&v) + 4);
}
void Put64(std::vector<uint8_t>* o, uint64_t v) {
  o->insert(o->end(), reinterpret_cast<uint8_t*>(&v), reinterpret_cast<uint8_t*>(&v) + 8);
}
}  // namespace

void EncodeAedat4EventPacket(const EventView& ev, std::vector<uint8_t>* o) {
  // [size][root 16]["EVTS"][vtable: 6, 8, 4; pad][table: soffset 8, uoffset 8][pad][count][events]
  const size_t body = 32 + 16 * ev.size;
  Put32(o, static_cast<uint32_t>(body));
  Put32(o, 16);
  o->insert(o->end(), {'E', 'V', 'T', 'S'});
  Put16(o, 6);
  Put16(o, 8);
  Put16(o, 4);
  Put16(o, 0);
  Put32(o, 8);
  Put32(o, 8);
  Put32(o, 0);
  Put32(o, static_cast<uint32_t>(ev.size));
  for (size_t i = 0; i < ev.size; ++i) {
    Put64(o, static_cast<uint64_t>(ev.t_ns[i] / 1000));
    Put16(o, ev.x[i]);
    Put16(o, ev.y[i]);
    Put32(o, ev.polarity[i] ? 1u : 0u);
  }
}

Status WriteAedat4Events(const std::string& path, int compression, const EventStream& left,
                         const EventStream* right, int width, int height, size_t per_packet) {
  if (compression != 0 && compression != 1 && compression != 3)
    return Status::Error("aedat4 writer: compression must be 0, 1 or 3");
  std::string xml = "<dv version=\"2.0\"><node name=\"outInfo\" path=\"/mainloop/Recorder/outInfo/\">";
  for (int s = 0; s < (right ? 2 : 1); ++s) {
    const std::string id = std::to_string(s), p = "/mainloop/Recorder/outInfo/" + id + "/";
    xml += "<node name=\"" + id + "\" path=\"" + p +
           "\"><attr key=\"originalOutputName\" type=\"string\">events" + (s ? "_right" : "") +
           "</attr><attr key=\"typeIdentifier\" type=\"string\">EVTS</attr><node name=\"info\" path=\"" + p +
           "info/\"><attr key=\"sizeX\" type=\"int\">" + std::to_string(width) +
           "</attr><attr key=\"sizeY\" type=\"int\">" + std::to_string(height) + "</attr></node></node>";
  }
  xml += "</node></dv>";
  std::vector<uint8_t> io;
  Put32(&io, 16);
  Put16(&io, 10);
  Put16(&io, 20);
  Put16(&io, 4);
  Put16(&io, 8);
  Put16(&io, 16);
  Put16(&io, 0);
  Put32(&io, 12);
  Put32(&io, static_cast<uint32_t>(compression));
  Put64(&io, static_cast<uint64_t>(int64_t{-1}));
  Put32(&io, 4);
  Put32(&io, static_cast<uint32_t>(xml.size()));
  io.insert(io.end(), xml.begin(), xml.end());
  io.push_back(0);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return Status::Error(path + ": cannot open for writing");
  std::vector<uint8_t> out(kMagic, kMagic + kMagicSize);
  Put32(&out, static_cast<uint32_t>(io.size()));
  out.insert(out.end(), io.begin(), io.end());
  std::vector<uint8_t> plain, packed;
  const EventStream* cams[2] = {&left, right};
  size_t at[2] = {0, 0};
  bool ok = true;
  while (ok) {
    // The camera whose next packet starts first.
    int s = -1;
    for (int k = 0; k < 2; ++k)
      if (cams[k] && at[k] < cams[k]->size() && (s < 0 || cams[k]->t_ns()[at[k]] < cams[s]->t_ns()[at[s]]))
        s = k;
    if (s < 0) break;
    const size_t end = std::min(cams[s]->size(), at[s] + per_packet);
    plain.clear();
    EncodeAedat4EventPacket(cams[s]->SliceIndex(at[s], end), &plain);
    at[s] = end;
    if (compression == 0) {
      packed = plain;
    } else if (compression == 1) {
      packed.resize(LZ4F_compressFrameBound(plain.size(), nullptr));
      const size_t n = LZ4F_compressFrame(packed.data(), packed.size(), plain.data(), plain.size(), nullptr);
      ok = !LZ4F_isError(n);
      packed.resize(ok ? n : 0);
    } else {
      packed.resize(ZSTD_compressBound(plain.size()));
      const size_t n = ZSTD_compress(packed.data(), packed.size(), plain.data(), plain.size(), 3);
      ok = !ZSTD_isError(n);
      packed.resize(ok ? n : 0);
    }
    Put32(&out, static_cast<uint32_t>(s));
    Put32(&out, static_cast<uint32_t>(packed.size()));
    out.insert(out.end(), packed.begin(), packed.end());
    if (out.size() > (8u << 20)) {
      ok = ok && std::fwrite(out.data(), 1, out.size(), f) == out.size();
      out.clear();
    }
  }
  ok = ok && std::fwrite(out.data(), 1, out.size(), f) == out.size();
  ok = std::fclose(f) == 0 && ok;
  return ok ? Status::Ok() : Status::Error(path + ": write failed");
}

void RegisterAedat4Format() {
  RegisterSequenceFormat(
      "aedat4", [](const std::string& p) { return IsAedat4File(p); },
      [](const std::string& path, const SequenceOpenOptions& opts, std::unique_ptr<Sequence>* out) {
        DatasetConfig config;
        EVTRACK_RETURN_IF_ERROR(LoadDatasetConfig(opts.dataset_config, &config));
        return OpenAedat4Sequence(path, config, out);
      });
}

}  // namespace evtrack
