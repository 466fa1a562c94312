#pragma once
// ROS bag v2.0 reader with no ROS dependency.
//
// Format (wiki.ros.org/Bags/Format/2.0): the line "#ROSBAG V2.0\n", then
// records <u32 header_len><header><u32 data_len><data>; a header is a list of
// fields <u32 field_len>"name=value" (value binary). All integers little
// endian. Op codes: 0x02 message data, 0x03 bag header, 0x04 index data,
// 0x05 chunk, 0x06 chunk info, 0x07 connection. A ros::Time is u32 sec + u32
// nsec, converted to int64 ns exactly.
//
// BagReader::Open reads only the bag header and the index at its end
// (connection + chunk-info records). A BagCursor then streams messages chunk
// by chunk (compression "none", "bz2" or "lz4" - the LZ4 frame format, as
// roslz4 writes it), holding one chunk in memory, skipping chunks without a
// wanted connection or outside the time range without reading them.
//
// Every error names the file and the byte offset (and, inside a chunk, the
// chunk's file offset and the offset within the uncompressed chunk).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/status.h"

namespace evtrack {

struct BagConnection {
  uint32_t id = 0;
  std::string topic;
  std::string type;  // e.g. "dvs_msgs/EventArray"
  std::string md5sum;
  std::string message_definition;
  std::string callerid;
  bool latching = false;
};

struct BagChunkInfo {
  uint64_t chunk_pos = 0;  // file offset of the chunk record
  int64_t start_ns = 0;    // earliest / latest message record time in the chunk
  int64_t end_ns = 0;
  // (connection id, message count) for each connection in the chunk.
  std::vector<std::pair<uint32_t, uint32_t>> counts;
};

// The bag's index: immutable after Open, shared by every cursor.
struct BagIndex {
  std::string path;
  uint64_t file_size = 0;
  std::vector<BagConnection> connections;
  std::vector<BagChunkInfo> chunks;  // sorted by chunk_pos

  const BagConnection* FindConnection(uint32_t id) const;
  // Connections whose topic equals `topic` (a topic may have several).
  std::vector<const BagConnection*> ConnectionsOnTopic(const std::string& topic) const;
  // Total messages of a connection over all chunks (from the index).
  uint64_t MessageCount(uint32_t connection_id) const;
  // Earliest / latest message record time (0 if the bag has no chunks).
  int64_t t_begin_ns() const;
  int64_t t_end_ns() const;
};

// One message, as a view into the cursor's chunk buffer: valid until the
// next call to BagCursor::Next.
struct BagMessage {
  const BagConnection* connection = nullptr;
  int64_t t_ns = 0;  // record (receive) time
  const uint8_t* data = nullptr;
  uint32_t size = 0;
  uint64_t chunk_pos = 0;        // file offset of the chunk record holding it
  uint64_t offset_in_chunk = 0;  // offset of the message record in the uncompressed chunk
};

struct BagFilter {
  std::vector<std::string> topics;  // empty: every topic
  int64_t t0_ns = INT64_MIN;        // messages with t0 <= record time < t1
  int64_t t1_ns = INT64_MAX;
};

// A byte buffer that grows without zero-filling (contents are not kept when
// it grows): chunk buffers are overwritten entirely on every use.
class ByteBuffer {
 public:
  void resize(size_t n) {
    if (n > cap_) {
      cap_ = std::max(n, cap_ + cap_ / 2);
      p_.reset(new uint8_t[cap_]);
    }
    size_ = n;
  }
  uint8_t* data() { return p_.get(); }
  const uint8_t* data() const { return p_.get(); }
  size_t size() const { return size_; }

 private:
  std::unique_ptr<uint8_t[]> p_;
  size_t size_ = 0, cap_ = 0;
};

class BagCursor {
 public:
  ~BagCursor();
  BagCursor(const BagCursor&) = delete;
  BagCursor& operator=(const BagCursor&) = delete;
  // Fills *msg with the next matching message (file order) and returns true;
  // returns false at the end or on error (then status() is not ok).
  bool Next(BagMessage* msg);
  const Status& status() const { return status_; }
  const BagIndex& index() const { return *index_; }

 private:
  friend class BagReader;
  BagCursor(std::shared_ptr<const BagIndex> index, const BagFilter& filter);
  Status LoadChunk(const BagChunkInfo& chunk);
  bool Wanted(uint32_t connection_id) const;
  bool ChunkWanted(const BagChunkInfo& chunk) const;

  std::shared_ptr<const BagIndex> index_;
  BagFilter filter_;
  std::vector<uint32_t> wanted_ids_;  // sorted; empty + all_topics_ = everything
  bool all_topics_ = true;
  std::FILE* file_ = nullptr;
  size_t next_chunk_ = 0;
  uint64_t chunk_pos_ = 0;
  ByteBuffer raw_;   // chunk data as stored
  ByteBuffer data_;  // uncompressed chunk data
  const uint8_t* chunk_data_ = nullptr;
  size_t chunk_size_ = 0;
  size_t pos_in_chunk_ = 0;
  bool in_chunk_ = false;
  void* lz4_ctx_ = nullptr;
  Status status_;
};

class BagReader {
 public:
  // Reads the header and the index. Errors: not a bag (wrong magic), an
  // unindexed bag (index_pos = 0: run `rosbag reindex`), any length field
  // pointing past the end of the file, malformed records.
  static Status Open(const std::string& path, std::unique_ptr<BagReader>* out);
  const BagIndex& index() const { return *index_; }
  std::shared_ptr<const BagIndex> shared_index() const { return index_; }
  // A fresh cursor at the start of the bag (each cursor has its own file handle).
  Status OpenCursor(const BagFilter& filter, std::unique_ptr<BagCursor>* out) const;

 private:
  std::shared_ptr<const BagIndex> index_;
};

// True if the file starts with the bag v2.0 magic line.
bool LooksLikeBag(const std::string& path);

// Little-endian helpers shared with the message decoders.
inline uint32_t LoadU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
inline uint64_t LoadU64(const uint8_t* p) {
  return static_cast<uint64_t>(LoadU32(p)) | (static_cast<uint64_t>(LoadU32(p + 4)) << 32);
}
// ros::Time (u32 sec, u32 nsec) -> ns.
inline int64_t RosTimeToNs(uint32_t sec, uint32_t nsec) {
  return static_cast<int64_t>(sec) * 1000000000LL + static_cast<int64_t>(nsec);
}

}  // namespace evtrack
