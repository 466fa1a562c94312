#include "core/io/rosbag.h"

#include <bzlib.h>
#include <lz4frame.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <string_view>

namespace evtrack {

namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr size_t kMagicLen = 13;
constexpr uint8_t kOpMessage = 0x02, kOpBagHeader = 0x03, kOpIndex = 0x04, kOpChunk = 0x05,
                  kOpChunkInfo = 0x06, kOpConnection = 0x07;

std::string At(const std::string& path, uint64_t offset) {
  return path + ": byte " + std::to_string(offset) + ": ";
}

// Iterates "name=value" fields of a record header held in [p, p + n).
// Calls fn(name, value) for each; returns false on a malformed header and
// sets *bad_at to the offset of the bad field within the header.
template <typename Fn>
bool ForEachField(const uint8_t* p, size_t n, Fn fn, size_t* bad_at, std::string* why) {
  size_t i = 0;
  while (i < n) {
    if (n - i < 4) {
      *bad_at = i;
      *why = "truncated field length";
      return false;
    }
    const uint32_t len = LoadU32(p + i);
    if (len > n - i - 4) {
      *bad_at = i;
      *why = "field length " + std::to_string(len) + " points past the end of the record header";
      return false;
    }
    const char* f = reinterpret_cast<const char*>(p + i + 4);
    const void* eq = std::memchr(f, '=', len);
    if (eq == nullptr) {
      *bad_at = i;
      *why = "field without '='";
      return false;
    }
    const size_t name_len = static_cast<const char*>(eq) - f;
    fn(std::string_view(f, name_len), std::string_view(f + name_len + 1, len - name_len - 1));
    i += 4 + len;
  }
  return true;
}

bool FieldU32(std::string_view v, uint32_t* out) {
  if (v.size() != 4) return false;
  *out = LoadU32(reinterpret_cast<const uint8_t*>(v.data()));
  return true;
}
bool FieldU64(std::string_view v, uint64_t* out) {
  if (v.size() != 8) return false;
  *out = LoadU64(reinterpret_cast<const uint8_t*>(v.data()));
  return true;
}
bool FieldTime(std::string_view v, int64_t* t_ns) {
  if (v.size() != 8) return false;
  const uint8_t* p = reinterpret_cast<const uint8_t*>(v.data());
  *t_ns = RosTimeToNs(LoadU32(p), LoadU32(p + 4));
  return true;
}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

bool ReadAt(std::FILE* f, uint64_t offset, void* dst, size_t n) {
  if (fseeko(f, static_cast<off_t>(offset), SEEK_SET) != 0) return false;
  return std::fread(dst, 1, n, f) == n;
}

// A record read from the file: its header bytes and where its data lies.
struct RecordRef {
  uint64_t pos = 0;
  std::vector<uint8_t> header;
  uint64_t data_pos = 0;
  uint32_t data_len = 0;
  uint64_t end = 0;
};

Status ReadRecordHeader(std::FILE* f, const std::string& path, uint64_t file_size, uint64_t pos,
                        RecordRef* r) {
  r->pos = pos;
  uint8_t len4[4];
  if (pos + 4 > file_size || !ReadAt(f, pos, len4, 4))
    return Status::Error(At(path, pos) + "truncated file: record header length missing (file size " +
                         std::to_string(file_size) + ")");
  const uint32_t hlen = LoadU32(len4);
  if (pos + 4 + hlen + 4 > file_size)
    return Status::Error(At(path, pos) + "record header length " + std::to_string(hlen) +
                         " points past the end of the file (size " + std::to_string(file_size) + ")");
  r->header.resize(hlen);
  if (hlen > 0 && std::fread(r->header.data(), 1, hlen, f) != hlen)
    return Status::Error(At(path, pos + 4) + "read error");
  if (std::fread(len4, 1, 4, f) != 4) return Status::Error(At(path, pos + 4 + hlen) + "read error");
  r->data_len = LoadU32(len4);
  r->data_pos = pos + 4 + hlen + 4;
  if (r->data_pos + r->data_len > file_size)
    return Status::Error(At(path, pos + 4 + hlen) + "record data length " + std::to_string(r->data_len) +
                         " points past the end of the file (size " + std::to_string(file_size) + ")");
  r->end = r->data_pos + r->data_len;
  return Status::Ok();
}

// Parses a connection header ("topic=...", "type=...", ...) in data.
Status ParseConnectionData(const uint8_t* data, size_t n, BagConnection* c, const std::string& where) {
  size_t bad = 0;
  std::string why;
  const bool ok = ForEachField(
      data, n,
      [&](std::string_view name, std::string_view value) {
        if (name == "type")
          c->type.assign(value);
        else if (name == "md5sum")
          c->md5sum.assign(value);
        else if (name == "message_definition")
          c->message_definition.assign(value);
        else if (name == "callerid")
          c->callerid.assign(value);
        else if (name == "latching")
          c->latching = value == "1";
        else if (name == "topic" && c->topic.empty())
          c->topic.assign(value);
      },
      &bad, &why);
  if (!ok) return Status::Error(where + "connection header, offset " + std::to_string(bad) + ": " + why);
  return Status::Ok();
}

}  // namespace

// ---------------------------------------------------------------- BagIndex

const BagConnection* BagIndex::FindConnection(uint32_t id) const {
  for (const BagConnection& c : connections)
    if (c.id == id) return &c;
  return nullptr;
}

std::vector<const BagConnection*> BagIndex::ConnectionsOnTopic(const std::string& topic) const {
  std::vector<const BagConnection*> out;
  for (const BagConnection& c : connections)
    if (c.topic == topic) out.push_back(&c);
  return out;
}

uint64_t BagIndex::MessageCount(uint32_t connection_id) const {
  uint64_t n = 0;
  for (const BagChunkInfo& ch : chunks)
    for (const auto& [id, count] : ch.counts)
      if (id == connection_id) n += count;
  return n;
}

int64_t BagIndex::t_begin_ns() const {
  if (chunks.empty()) return 0;
  int64_t t = INT64_MAX;
  for (const BagChunkInfo& c : chunks) t = std::min(t, c.start_ns);
  return t;
}

int64_t BagIndex::t_end_ns() const {
  if (chunks.empty()) return 0;
  int64_t t = INT64_MIN;
  for (const BagChunkInfo& c : chunks) t = std::max(t, c.end_ns);
  return t;
}

// ---------------------------------------------------------------- BagReader

bool LooksLikeBag(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) return false;
  char buf[kMagicLen];
  return std::fread(buf, 1, kMagicLen, f.get()) == kMagicLen && std::memcmp(buf, kMagic, kMagicLen) == 0;
}

Status BagReader::Open(const std::string& path, std::unique_ptr<BagReader>* out) {
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) return Status::Error(path + ": cannot open file");
  auto index = std::make_shared<BagIndex>();
  index->path = path;
  if (fseeko(f.get(), 0, SEEK_END) != 0) return Status::Error(path + ": cannot seek");
  index->file_size = static_cast<uint64_t>(ftello(f.get()));
  char magic[kMagicLen];
  if (index->file_size < kMagicLen || !ReadAt(f.get(), 0, magic, kMagicLen))
    return Status::Error(At(path, 0) + "truncated file: too short for the bag magic line");
  if (std::memcmp(magic, kMagic, kMagicLen) != 0) {
    if (std::memcmp(magic, "#ROSBAG V", 9) == 0)
      return Status::Error(At(path, 0) + "unsupported bag version '" +
                           std::string(magic, magic + kMagicLen - 1) + "' (only V2.0 is read)");
    return Status::Error(At(path, 0) + "wrong magic: not a ROS bag v2.0 file");
  }

  // Bag header record.
  RecordRef rec;
  EVTRACK_RETURN_IF_ERROR(ReadRecordHeader(f.get(), path, index->file_size, kMagicLen, &rec));
  uint8_t op = 0xff;
  uint64_t index_pos = 0;
  uint32_t conn_count = 0, chunk_count = 0;
  size_t bad = 0;
  std::string why;
  bool field_ok = true;
  if (!ForEachField(
          rec.header.data(), rec.header.size(),
          [&](std::string_view name, std::string_view v) {
            if (name == "op") {
              field_ok &= v.size() == 1;
              if (v.size() == 1) op = static_cast<uint8_t>(v[0]);
            } else if (name == "index_pos") {
              field_ok &= FieldU64(v, &index_pos);
            } else if (name == "conn_count") {
              field_ok &= FieldU32(v, &conn_count);
            } else if (name == "chunk_count") {
              field_ok &= FieldU32(v, &chunk_count);
            }
          },
          &bad, &why))
    return Status::Error(At(path, kMagicLen + 4 + bad) + "bag header record: " + why);
  if (!field_ok) return Status::Error(At(path, kMagicLen) + "bag header record: a field has the wrong size");
  if (op != kOpBagHeader)
    return Status::Error(At(path, kMagicLen) + "expected the bag header record (op 0x03), got op " +
                         std::to_string(op));
  if (index_pos == 0)
    return Status::Error(path +
                         ": the bag is not indexed (index_pos = 0; recording was interrupted?): run "
                         "`rosbag reindex` on it");
  if (index_pos < rec.end || index_pos >= index->file_size)
    return Status::Error(At(path, kMagicLen) + "index_pos " + std::to_string(index_pos) +
                         " points outside the file (size " + std::to_string(index->file_size) + ")");

  // Index section: conn_count connection records, then chunk_count chunk infos.
  uint64_t pos = index_pos;
  std::vector<uint8_t> data;
  while (pos < index->file_size &&
         (index->connections.size() < conn_count || index->chunks.size() < chunk_count)) {
    EVTRACK_RETURN_IF_ERROR(ReadRecordHeader(f.get(), path, index->file_size, pos, &rec));
    op = 0xff;
    uint32_t conn = 0, ver = 0, count = 0;
    uint64_t chunk_pos = 0;
    int64_t start_ns = 0, end_ns = 0;
    std::string topic;
    field_ok = true;
    if (!ForEachField(
            rec.header.data(), rec.header.size(),
            [&](std::string_view name, std::string_view v) {
              if (name == "op") {
                field_ok &= v.size() == 1;
                if (v.size() == 1) op = static_cast<uint8_t>(v[0]);
              } else if (name == "conn") {
                field_ok &= FieldU32(v, &conn);
              } else if (name == "topic") {
                topic.assign(v);
              } else if (name == "ver") {
                field_ok &= FieldU32(v, &ver);
              } else if (name == "chunk_pos") {
                field_ok &= FieldU64(v, &chunk_pos);
              } else if (name == "start_time") {
                field_ok &= FieldTime(v, &start_ns);
              } else if (name == "end_time") {
                field_ok &= FieldTime(v, &end_ns);
              } else if (name == "count") {
                field_ok &= FieldU32(v, &count);
              }
            },
            &bad, &why))
      return Status::Error(At(path, pos + 4 + bad) + "index record header: " + why);
    if (!field_ok) return Status::Error(At(path, pos) + "index record: a field has the wrong size");
    data.resize(rec.data_len);
    if (rec.data_len > 0 && !ReadAt(f.get(), rec.data_pos, data.data(), rec.data_len))
      return Status::Error(At(path, rec.data_pos) + "read error");
    if (op == kOpConnection) {
      BagConnection c;
      c.id = conn;
      c.topic = topic;
      EVTRACK_RETURN_IF_ERROR(ParseConnectionData(data.data(), data.size(), &c, At(path, rec.data_pos)));
      index->connections.push_back(std::move(c));
    } else if (op == kOpChunkInfo) {
      if (ver != 1)
        return Status::Error(At(path, pos) + "chunk info version " + std::to_string(ver) + " (expected 1)");
      if (static_cast<uint64_t>(count) * 8 != rec.data_len)
        return Status::Error(At(path, pos) + "chunk info: count " + std::to_string(count) +
                             " does not match its data length " + std::to_string(rec.data_len));
      if (chunk_pos < kMagicLen || chunk_pos >= index_pos)
        return Status::Error(At(path, pos) + "chunk info: chunk_pos " + std::to_string(chunk_pos) +
                             " points outside the data section");
      BagChunkInfo ci;
      ci.chunk_pos = chunk_pos;
      ci.start_ns = start_ns;
      ci.end_ns = end_ns;
      for (uint32_t k = 0; k < count; ++k)
        ci.counts.emplace_back(LoadU32(data.data() + 8 * k), LoadU32(data.data() + 8 * k + 4));
      index->chunks.push_back(std::move(ci));
    } else {
      return Status::Error(At(path, pos) + "unexpected record op " + std::to_string(op) +
                           " in the index section (expected connection 0x07 or chunk info 0x06)");
    }
    pos = rec.end;
  }
  if (index->connections.size() != conn_count || index->chunks.size() != chunk_count)
    return Status::Error(path + ": truncated index: expected " + std::to_string(conn_count) +
                         " connections and " + std::to_string(chunk_count) + " chunk infos, found " +
                         std::to_string(index->connections.size()) + " and " +
                         std::to_string(index->chunks.size()));
  std::sort(index->chunks.begin(), index->chunks.end(),
            [](const BagChunkInfo& a, const BagChunkInfo& b) { return a.chunk_pos < b.chunk_pos; });
  out->reset(new BagReader());
  (*out)->index_ = std::move(index);
  return Status::Ok();
}

Status BagReader::OpenCursor(const BagFilter& filter, std::unique_ptr<BagCursor>* out) const {
  std::unique_ptr<BagCursor> c(new BagCursor(index_, filter));
  c->file_ = std::fopen(index_->path.c_str(), "rb");
  if (!c->file_) return Status::Error(index_->path + ": cannot open file");
  *out = std::move(c);
  return Status::Ok();
}

// ---------------------------------------------------------------- BagCursor

BagCursor::BagCursor(std::shared_ptr<const BagIndex> index, const BagFilter& filter)
    : index_(std::move(index)), filter_(filter) {
  all_topics_ = filter_.topics.empty();
  for (const BagConnection& c : index_->connections)
    if (std::find(filter_.topics.begin(), filter_.topics.end(), c.topic) != filter_.topics.end())
      wanted_ids_.push_back(c.id);
  std::sort(wanted_ids_.begin(), wanted_ids_.end());
}

BagCursor::~BagCursor() {
  if (file_) std::fclose(file_);
  if (lz4_ctx_) LZ4F_freeDecompressionContext(static_cast<LZ4F_dctx*>(lz4_ctx_));
}

bool BagCursor::Wanted(uint32_t id) const {
  return all_topics_ || std::binary_search(wanted_ids_.begin(), wanted_ids_.end(), id);
}

bool BagCursor::ChunkWanted(const BagChunkInfo& ch) const {
  if (ch.end_ns < filter_.t0_ns || ch.start_ns >= filter_.t1_ns) return false;
  if (all_topics_) return true;
  for (const auto& [id, count] : ch.counts)
    if (count > 0 && Wanted(id)) return true;
  return false;
}

Status BagCursor::LoadChunk(const BagChunkInfo& ch) {
  const std::string& path = index_->path;
  RecordRef rec;
  EVTRACK_RETURN_IF_ERROR(ReadRecordHeader(file_, path, index_->file_size, ch.chunk_pos, &rec));
  uint8_t op = 0xff;
  uint32_t size = 0;
  std::string compression;
  bool field_ok = true, has_size = false;
  size_t bad = 0;
  std::string why;
  if (!ForEachField(
          rec.header.data(), rec.header.size(),
          [&](std::string_view name, std::string_view v) {
            if (name == "op") {
              field_ok &= v.size() == 1;
              if (v.size() == 1) op = static_cast<uint8_t>(v[0]);
            } else if (name == "compression") {
              compression.assign(v);
            } else if (name == "size") {
              field_ok &= FieldU32(v, &size);
              has_size = true;
            }
          },
          &bad, &why))
    return Status::Error(At(path, ch.chunk_pos + 4 + bad) + "chunk record header: " + why);
  if (!field_ok || !has_size)
    return Status::Error(At(path, ch.chunk_pos) + "chunk record: bad or missing 'size' field");
  if (op != kOpChunk)
    return Status::Error(At(path, ch.chunk_pos) + "expected a chunk record (op 0x05), got op " +
                         std::to_string(op));
  raw_.resize(rec.data_len);
  if (rec.data_len > 0 && !ReadAt(file_, rec.data_pos, raw_.data(), rec.data_len))
    return Status::Error(At(path, rec.data_pos) + "read error in chunk data");
  const std::string where = At(path, ch.chunk_pos) + "chunk (compression '" + compression + "'): ";
  // Plausibility of the uncompressed size before allocating it: LZ4 cannot
  // expand more than ~255x; bz2 chunks are capped at 1 GiB.
  const uint64_t max_size = compression == "lz4" ? 256ull * rec.data_len + 65536 : (1ull << 30);
  if (size > max_size)
    return Status::Error(where + "size field " + std::to_string(size) + " is implausible for " +
                         std::to_string(rec.data_len) + " stored bytes");
  if (compression == "none") {
    if (rec.data_len != size)
      return Status::Error(where + "data length " + std::to_string(rec.data_len) +
                           " differs from its size field " + std::to_string(size));
    chunk_data_ = raw_.data();
    chunk_size_ = raw_.size();
  } else if (compression == "bz2") {
    data_.resize(size);
    unsigned int dst_len = size;
    const int rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(data_.data()), &dst_len,
                                              reinterpret_cast<char*>(raw_.data()),
                                              static_cast<unsigned int>(raw_.size()), 0, 0);
    if (rc != BZ_OK)
      return Status::Error(where + "does not decompress (libbz2 error " + std::to_string(rc) + ")");
    if (dst_len != size)
      return Status::Error(where + "decompressed to " + std::to_string(dst_len) + " bytes, size field says " +
                           std::to_string(size));
    chunk_data_ = data_.data();
    chunk_size_ = size;
  } else if (compression == "lz4") {
    if (lz4_ctx_ == nullptr) {
      LZ4F_dctx* ctx = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
        return Status::Error(where + "cannot create an LZ4 decompression context");
      lz4_ctx_ = ctx;
    }
    LZ4F_dctx* ctx = static_cast<LZ4F_dctx*>(lz4_ctx_);
    LZ4F_resetDecompressionContext(ctx);
    // LZ4F decodes straight into dst only when dst can hold a whole block
    // (up to 4 MB); otherwise it goes through its own buffer. Give it room.
    data_.resize(static_cast<size_t>(size) + (4u << 20));
    size_t in_pos = 0, out_pos = 0;
    size_t rc = 1;
    while (rc != 0) {
      size_t in_n = raw_.size() - in_pos, out_n = data_.size() - out_pos;
      LZ4F_decompressOptions_t opts{};
      opts.stableDst = 1;
      rc = LZ4F_decompress(ctx, data_.data() + out_pos, &out_n, raw_.data() + in_pos, &in_n, &opts);
      if (LZ4F_isError(rc))
        return Status::Error(where + "does not decompress (lz4: " + LZ4F_getErrorName(rc) + ")");
      in_pos += in_n;
      out_pos += out_n;
      if (rc != 0 && in_n == 0 && out_n == 0)
        return Status::Error(where +
                             "does not decompress (lz4 frame truncated or larger than its size field " +
                             std::to_string(size) + ")");
    }
    if (out_pos != size)
      return Status::Error(where + "decompressed to " + std::to_string(out_pos) + " bytes, size field says " +
                           std::to_string(size));
    chunk_data_ = data_.data();
    chunk_size_ = size;
  } else {
    return Status::Error(At(path, ch.chunk_pos) + "unknown chunk compression '" + compression +
                         "' (supported: none, bz2, lz4)");
  }
  chunk_pos_ = ch.chunk_pos;
  pos_in_chunk_ = 0;
  in_chunk_ = true;
  return Status::Ok();
}

bool BagCursor::Next(BagMessage* msg) {
  if (!status_.ok()) return false;
  for (;;) {
    if (!in_chunk_) {
      while (next_chunk_ < index_->chunks.size() && !ChunkWanted(index_->chunks[next_chunk_])) ++next_chunk_;
      if (next_chunk_ >= index_->chunks.size()) return false;
      status_ = LoadChunk(index_->chunks[next_chunk_++]);
      if (!status_.ok()) return false;
    }
    const uint8_t* d = chunk_data_;
    const size_t n = chunk_size_;
    while (pos_in_chunk_ < n) {
      const size_t rec_pos = pos_in_chunk_;
      auto where = [&] {
        return At(index_->path, chunk_pos_) + "chunk, offset " + std::to_string(rec_pos) + " of " +
               std::to_string(n) + " (uncompressed): ";
      };
      if (n - rec_pos < 4) {
        status_ = Status::Error(where() + "truncated record header length");
        return false;
      }
      const uint32_t hlen = LoadU32(d + rec_pos);
      if (hlen > n - rec_pos - 4 || n - rec_pos - 4 - hlen < 4) {
        status_ = Status::Error(where() + "record header length " + std::to_string(hlen) +
                                " points past the end of the chunk");
        return false;
      }
      const uint8_t* h = d + rec_pos + 4;
      const uint32_t dlen = LoadU32(h + hlen);
      const size_t data_pos = rec_pos + 8 + hlen;
      if (dlen > n - data_pos) {
        status_ = Status::Error(where() + "record data length " + std::to_string(dlen) +
                                " points past the end of the chunk");
        return false;
      }
      pos_in_chunk_ = data_pos + dlen;
      uint8_t op = 0xff;
      uint32_t conn = 0;
      int64_t t_ns = 0;
      bool has_conn = false, has_time = false, field_ok = true;
      size_t bad = 0;
      std::string why;
      if (!ForEachField(
              h, hlen,
              [&](std::string_view name, std::string_view v) {
                if (name == "op") {
                  field_ok &= v.size() == 1;
                  if (v.size() == 1) op = static_cast<uint8_t>(v[0]);
                } else if (name == "conn") {
                  field_ok &= FieldU32(v, &conn);
                  has_conn = true;
                } else if (name == "time") {
                  field_ok &= FieldTime(v, &t_ns);
                  has_time = true;
                }
              },
              &bad, &why)) {
        status_ = Status::Error(where() + "record header: " + why);
        return false;
      }
      if (op == kOpConnection || op == kOpIndex) continue;  // connections are known from the index
      if (op != kOpMessage) {
        status_ = Status::Error(where() + "unexpected record op " + std::to_string(op) + " inside a chunk");
        return false;
      }
      if (!field_ok || !has_conn || !has_time) {
        status_ = Status::Error(where() + "message record without valid 'conn' and 'time' fields");
        return false;
      }
      if (!Wanted(conn) || t_ns < filter_.t0_ns || t_ns >= filter_.t1_ns) continue;
      const BagConnection* c = index_->FindConnection(conn);
      if (c == nullptr) {
        status_ = Status::Error(where() + "message on connection " + std::to_string(conn) +
                                " which the index does not list");
        return false;
      }
      msg->connection = c;
      msg->t_ns = t_ns;
      msg->data = d + data_pos;
      msg->size = dlen;
      msg->chunk_pos = chunk_pos_;
      msg->offset_in_chunk = rec_pos;
      return true;
    }
    in_chunk_ = false;
  }
}

}  // namespace evtrack
