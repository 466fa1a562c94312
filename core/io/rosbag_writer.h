#pragma once
// A small ROS bag v2.0 writer (the layout `rosbag record` produces: bag
// header record padded to 4096 bytes, chunks each followed by their index
// data records, then connection and chunk-info records at index_pos).
// Used by the tests and benchmarks to make fixtures and by anyone who wants
// to hand a bag to ROS tools. Chunk compression: "none", "bz2" or "lz4"
// (LZ4 frame, independent blocks, 1 MB block size, content checksum, no
// content size: the same frame header roslz4 writes).
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "core/status.h"

namespace evtrack {

class BagWriter {
 public:
  BagWriter() = default;
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // chunk_threshold: uncompressed bytes after which a chunk is closed.
  Status Open(const std::string& path, const std::string& compression = "none",
              size_t chunk_threshold = 768 * 1024);
  // Returns the connection id.
  uint32_t AddConnection(const std::string& topic, const std::string& type, const std::string& md5sum = "*",
                         const std::string& message_definition = "");
  // Appends a message (record time t_ns >= 0).
  Status Write(uint32_t connection, int64_t t_ns, const std::vector<uint8_t>& data) {
    return Write(connection, t_ns, data.data(), data.size());
  }
  Status Write(uint32_t connection, int64_t t_ns, const uint8_t* data, size_t size);
  // Flushes the last chunk, writes the index and rewrites the bag header.
  Status Close();

 private:
  struct Conn {
    std::string topic, type, md5sum, definition;
  };
  struct IndexEntry {
    uint32_t conn;
    int64_t t_ns;
    uint32_t offset;
  };
  struct ChunkInfo {
    uint64_t pos;
    int64_t start_ns, end_ns;
    std::vector<std::pair<uint32_t, uint32_t>> counts;
  };
  Status FlushChunk();
  Status WriteBytes(const std::vector<uint8_t>& bytes);

  std::FILE* file_ = nullptr;
  std::string path_;
  std::string compression_;
  size_t chunk_threshold_ = 0;
  std::vector<Conn> conns_;
  std::vector<uint8_t> chunk_;  // uncompressed records of the open chunk
  std::vector<IndexEntry> chunk_index_;
  std::vector<bool> conn_in_chunk_;
  std::vector<ChunkInfo> chunk_infos_;
  uint64_t pos_ = 0;
};

// Record-building helpers (also used by tests to forge damaged bags).
void AppendU32(std::vector<uint8_t>* out, uint32_t v);
void AppendU64(std::vector<uint8_t>* out, uint64_t v);
void AppendBagField(std::vector<uint8_t>* header, const std::string& name, const std::string& value);
void AppendBagFieldU32(std::vector<uint8_t>* header, const std::string& name, uint32_t v);
void AppendBagFieldU64(std::vector<uint8_t>* header, const std::string& name, uint64_t v);
void AppendBagFieldTime(std::vector<uint8_t>* header, const std::string& name, int64_t t_ns);
void AppendBagRecord(std::vector<uint8_t>* out, const std::vector<uint8_t>& header, const uint8_t* data,
                     size_t size);

}  // namespace evtrack
