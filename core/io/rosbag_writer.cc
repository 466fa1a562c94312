#include "core/io/rosbag_writer.h"

#include <bzlib.h>
#include <lz4frame.h>

#include <algorithm>
#include <cstring>

namespace evtrack {

void AppendU32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void AppendU64(std::vector<uint8_t>* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void AppendBagField(std::vector<uint8_t>* h, const std::string& name, const std::string& value) {
  AppendU32(h, static_cast<uint32_t>(name.size() + 1 + value.size()));
  h->insert(h->end(), name.begin(), name.end());
  h->push_back('=');
  h->insert(h->end(), value.begin(), value.end());
}
void AppendBagFieldU32(std::vector<uint8_t>* h, const std::string& name, uint32_t v) {
  std::vector<uint8_t> b;
  AppendU32(&b, v);
  AppendBagField(h, name, std::string(b.begin(), b.end()));
}
void AppendBagFieldU64(std::vector<uint8_t>* h, const std::string& name, uint64_t v) {
  std::vector<uint8_t> b;
  AppendU64(&b, v);
  AppendBagField(h, name, std::string(b.begin(), b.end()));
}
void AppendBagFieldTime(std::vector<uint8_t>* h, const std::string& name, int64_t t_ns) {
  std::vector<uint8_t> b;
  AppendU32(&b, static_cast<uint32_t>(t_ns / 1000000000LL));
  AppendU32(&b, static_cast<uint32_t>(t_ns % 1000000000LL));
  AppendBagField(h, name, std::string(b.begin(), b.end()));
}
void AppendBagRecord(std::vector<uint8_t>* out, const std::vector<uint8_t>& header, const uint8_t* data,
                     size_t size) {
  AppendU32(out, static_cast<uint32_t>(header.size()));
  out->insert(out->end(), header.begin(), header.end());
  AppendU32(out, static_cast<uint32_t>(size));
  if (size > 0) out->insert(out->end(), data, data + size);
}

namespace {
std::string Op(uint8_t op) { return std::string(1, static_cast<char>(op)); }

std::vector<uint8_t> ConnectionRecord(uint32_t id, const std::string& topic, const std::string& type,
                                      const std::string& md5, const std::string& def) {
  std::vector<uint8_t> h, d, rec;
  AppendBagField(&h, "op", Op(0x07));
  AppendBagFieldU32(&h, "conn", id);
  AppendBagField(&h, "topic", topic);
  AppendBagField(&d, "topic", topic);
  AppendBagField(&d, "type", type);
  AppendBagField(&d, "md5sum", md5);
  AppendBagField(&d, "message_definition", def);
  AppendBagRecord(&rec, h, d.data(), d.size());
  return rec;
}

std::vector<uint8_t> BagHeaderRecord(uint64_t index_pos, uint32_t conn_count, uint32_t chunk_count) {
  std::vector<uint8_t> h, rec;
  AppendBagField(&h, "op", Op(0x03));
  AppendBagFieldU64(&h, "index_pos", index_pos);
  AppendBagFieldU32(&h, "conn_count", conn_count);
  AppendBagFieldU32(&h, "chunk_count", chunk_count);
  // rosbag pads the bag header record to 4096 bytes with spaces.
  const size_t pad = 4096 - (4 + h.size() + 4);
  std::vector<uint8_t> spaces(pad, ' ');
  AppendBagRecord(&rec, h, spaces.data(), spaces.size());
  return rec;
}
}  // namespace

BagWriter::~BagWriter() {
  if (file_) std::fclose(file_);
}

Status BagWriter::WriteBytes(const std::vector<uint8_t>& b) {
  if (!b.empty() && std::fwrite(b.data(), 1, b.size(), file_) != b.size())
    return Status::Error(path_ + ": write failed");
  pos_ += b.size();
  return Status::Ok();
}

Status BagWriter::Open(const std::string& path, const std::string& compression, size_t chunk_threshold) {
  if (compression != "none" && compression != "bz2" && compression != "lz4")
    return Status::Error(path + ": unknown bag compression '" + compression + "' (none, bz2, lz4)");
  path_ = path;
  compression_ = compression;
  chunk_threshold_ = chunk_threshold;
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) return Status::Error(path + ": cannot open for writing");
  const std::string magic = "#ROSBAG V2.0\n";
  EVTRACK_RETURN_IF_ERROR(WriteBytes(std::vector<uint8_t>(magic.begin(), magic.end())));
  return WriteBytes(BagHeaderRecord(0, 0, 0));
}

uint32_t BagWriter::AddConnection(const std::string& topic, const std::string& type,
                                  const std::string& md5sum, const std::string& message_definition) {
  conns_.push_back({topic, type, md5sum, message_definition});
  conn_in_chunk_.push_back(false);
  return static_cast<uint32_t>(conns_.size() - 1);
}

Status BagWriter::Write(uint32_t conn, int64_t t_ns, const uint8_t* data, size_t size) {
  if (!file_) return Status::Error("BagWriter: not open");
  if (conn >= conns_.size()) return Status::Error(path_ + ": unknown connection " + std::to_string(conn));
  if (!conn_in_chunk_[conn]) {
    const Conn& c = conns_[conn];
    const std::vector<uint8_t> rec = ConnectionRecord(conn, c.topic, c.type, c.md5sum, c.definition);
    chunk_.insert(chunk_.end(), rec.begin(), rec.end());
    conn_in_chunk_[conn] = true;
  }
  chunk_index_.push_back({conn, t_ns, static_cast<uint32_t>(chunk_.size())});
  std::vector<uint8_t> h;
  AppendBagField(&h, "op", Op(0x02));
  AppendBagFieldU32(&h, "conn", conn);
  AppendBagFieldTime(&h, "time", t_ns);
  AppendBagRecord(&chunk_, h, data, size);
  if (chunk_.size() >= chunk_threshold_) return FlushChunk();
  return Status::Ok();
}

Status BagWriter::FlushChunk() {
  if (chunk_index_.empty()) return Status::Ok();
  std::vector<uint8_t> stored;
  if (compression_ == "none") {
    stored = chunk_;
  } else if (compression_ == "bz2") {
    unsigned int n = static_cast<unsigned int>(chunk_.size() + chunk_.size() / 100 + 600);
    stored.resize(n);
    const int rc = BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(stored.data()), &n,
                                            reinterpret_cast<char*>(chunk_.data()),
                                            static_cast<unsigned int>(chunk_.size()), 9, 0, 30);
    if (rc != BZ_OK) return Status::Error(path_ + ": bz2 compression failed");
    stored.resize(n);
  } else {
    LZ4F_preferences_t prefs;
    std::memset(&prefs, 0, sizeof(prefs));
    prefs.frameInfo.blockSizeID = LZ4F_max1MB;
    prefs.frameInfo.blockMode = LZ4F_blockIndependent;
    prefs.frameInfo.contentChecksumFlag = LZ4F_contentChecksumEnabled;
    stored.resize(LZ4F_compressFrameBound(chunk_.size(), &prefs));
    const size_t n = LZ4F_compressFrame(stored.data(), stored.size(), chunk_.data(), chunk_.size(), &prefs);
    if (LZ4F_isError(n)) return Status::Error(path_ + ": lz4 compression failed");
    stored.resize(n);
  }
  ChunkInfo info;
  info.pos = pos_;
  info.start_ns = INT64_MAX;
  info.end_ns = INT64_MIN;
  std::vector<uint32_t> counts(conns_.size(), 0);
  for (const IndexEntry& e : chunk_index_) {
    info.start_ns = std::min(info.start_ns, e.t_ns);
    info.end_ns = std::max(info.end_ns, e.t_ns);
    ++counts[e.conn];
  }
  std::vector<uint8_t> h, rec;
  AppendBagField(&h, "op", Op(0x05));
  AppendBagField(&h, "compression", compression_);
  AppendBagFieldU32(&h, "size", static_cast<uint32_t>(chunk_.size()));
  AppendBagRecord(&rec, h, stored.data(), stored.size());
  // Index data records, one per connection in the chunk.
  for (uint32_t c = 0; c < conns_.size(); ++c) {
    if (counts[c] == 0) continue;
    info.counts.emplace_back(c, counts[c]);
    std::vector<uint8_t> ih, id;
    AppendBagField(&ih, "op", Op(0x04));
    AppendBagFieldU32(&ih, "ver", 1);
    AppendBagFieldU32(&ih, "conn", c);
    AppendBagFieldU32(&ih, "count", counts[c]);
    for (const IndexEntry& e : chunk_index_) {
      if (e.conn != c) continue;
      AppendU32(&id, static_cast<uint32_t>(e.t_ns / 1000000000LL));
      AppendU32(&id, static_cast<uint32_t>(e.t_ns % 1000000000LL));
      AppendU32(&id, e.offset);
    }
    AppendBagRecord(&rec, ih, id.data(), id.size());
  }
  EVTRACK_RETURN_IF_ERROR(WriteBytes(rec));
  chunk_infos_.push_back(std::move(info));
  chunk_.clear();
  chunk_index_.clear();
  std::fill(conn_in_chunk_.begin(), conn_in_chunk_.end(), false);
  return Status::Ok();
}

Status BagWriter::Close() {
  if (!file_) return Status::Error("BagWriter: not open");
  EVTRACK_RETURN_IF_ERROR(FlushChunk());
  const uint64_t index_pos = pos_;
  for (uint32_t c = 0; c < conns_.size(); ++c)
    EVTRACK_RETURN_IF_ERROR(WriteBytes(
        ConnectionRecord(c, conns_[c].topic, conns_[c].type, conns_[c].md5sum, conns_[c].definition)));
  for (const ChunkInfo& ci : chunk_infos_) {
    std::vector<uint8_t> h, d, rec;
    AppendBagField(&h, "op", Op(0x06));
    AppendBagFieldU32(&h, "ver", 1);
    AppendBagFieldU64(&h, "chunk_pos", ci.pos);
    AppendBagFieldTime(&h, "start_time", ci.start_ns);
    AppendBagFieldTime(&h, "end_time", ci.end_ns);
    AppendBagFieldU32(&h, "count", static_cast<uint32_t>(ci.counts.size()));
    for (const auto& [c, n] : ci.counts) {
      AppendU32(&d, c);
      AppendU32(&d, n);
    }
    AppendBagRecord(&rec, h, d.data(), d.size());
    EVTRACK_RETURN_IF_ERROR(WriteBytes(rec));
  }
  const std::vector<uint8_t> header = BagHeaderRecord(index_pos, static_cast<uint32_t>(conns_.size()),
                                                      static_cast<uint32_t>(chunk_infos_.size()));
  if (fseeko(file_, 13, SEEK_SET) != 0 ||
      std::fwrite(header.data(), 1, header.size(), file_) != header.size())
    return Status::Error(path_ + ": cannot rewrite the bag header");
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  return ok ? Status::Ok() : Status::Error(path_ + ": write failed");
}

}  // namespace evtrack
