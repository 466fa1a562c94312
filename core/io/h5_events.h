#pragma once
// Events in HDF5, DSEC layout (https://dsec.ifi.uzh.ch/data-format/):
//   events/x    u16   column
//   events/y    u16   row
//   events/t    u32   microseconds since t_offset
//   events/p    u8    polarity, 1 = ON
//   t_offset    i64   scalar, microseconds (absolute time of t = 0)
//   ms_to_idx   u64   ms_to_idx[k] = index of the first event with t >= 1000 k
//                     (k = 0 .. floor(t_last / 1000) + 1, so the last entry is
//                     the number of events)
// Absolute event time in ns = (t_offset + t) * 1000. Times that are not whole
// microseconds are truncated towards -infinity when written, so a round trip is
// exact only for whole-microsecond stamps (the simulator emits only those).
//
// Files are written chunked (65536 events) + shuffle (x, y, t) + deflate or
// LZ4 (H5Codec, core/io/h5_filters.h), without object timestamps, so the
// same input gives byte-identical files. The reader accepts any integer
// storage type (HDF5 converts) and does not need ms_to_idx (it is used to seek
// when present); it never loads the whole file. Compressed chunks need the
// matching HDF5 filter (deflate is built in; Blosc needs a plugin).
//
// Errors name the file and the dataset.
//
// Ordering and range policy: ReadUntil checks every delivered event against
// the previous one (also across calls); a decreasing events/t is an error
// naming the element. Equal stamps are delivered unchanged. |t| and
// |t_offset + t| must stay below 9e15 us (else an error naming the element);
// a dataset whose chunks are not all stored (it would read as fill values)
// and an ms_to_idx longer than the time span needs are refused at Open. The
// sensor size is not known here: the sequence readers (DSEC, the project's
// folder) check pixels.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/events.h"
#include "core/io/sequence.h"
#include "core/status.h"

namespace evtrack {

namespace h5 {
// HDF5 identifiers (hid_t is int64_t since HDF5 1.10; checked in the .cc), so
// this header does not need hdf5.h.
using Id = int64_t;
// Owning wrapper of an HDF5 id with the matching close function (H5Fclose, ...).
class Handle {
 public:
  using Closer = int (*)(Id);
  Handle() = default;
  Handle(Id id, Closer close) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      Reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  ~Handle() { Reset(); }
  void Reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  Id get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  Id id_ = -1;
  Closer close_ = nullptr;
};

// What h5::Read checks of a dataset, queried once: its chunk shape and
// filter pipeline, and, per chunk as reads reach it (its filter mask and
// stored size, H5Dget_chunk_info_by_coord), which filter decodes it last:
// the pipeline's head, or the first filter after an optional head that was
// skipped when the chunk was written (it did not shrink it), or none (no
// pipeline, or every filter skipped: the chunk is stored as it is, and must
// then have the chunk's size, which libhdf5 would otherwise trust and
// allocate). A read across chunks decoded last by different filters is
// refused (a file with two compressing filters, the first skipped in some
// chunks only). For one open dataset and one thread.
class ReadPlan {
 public:
  ReadPlan() = default;
  explicit ReadPlan(Id ds);
  bool ok() const { return ok_; }  // false: a chunk shape h5::Read refuses
  size_t chunk_bytes() const { return chunk_bytes_; }
  // *head = the id of the filter that decodes every chunk of `file_space`
  // (H5S_ALL: the whole dataset) last, -1 if none; returns < 0 if the read
  // must be refused (a damaged chunk, or chunks decoded by different ones).
  int Expect(Id ds, Id file_space, int* head);

 private:
  static constexpr uint8_t kUnknown = 0, kNoDecode = 1, kBad = 2, kFirstFilter = 3;
  static constexpr uint64_t kMaxCachedChunks = uint64_t{1} << 24;
  uint8_t ChunkVerdict(Id ds, const uint64_t* coord);
  bool ok_ = false, chunked_ = false;
  size_t chunk_bytes_ = 0;
  uint64_t file_bytes_ = 0;             // the file's size: no chunk is stored past it
  std::vector<uint64_t> chunk_, grid_;  // chunk dims; chunks along each dim
  std::vector<int> filters_;            // the pipeline, in write order
  std::vector<uint8_t> last_filter_;    // per chunk: kUnknown, kNoDecode, kBad, kFirstFilter + index
};
// H5Dread with the decoded-chunk check above; < 0 on failure, as H5Dread.
// With a plan (kept beside the open dataset): no per-read queries of the
// dataset's properties, each chunk's mask looked up once.
int Read(Id ds, ReadPlan* plan, Id mem_type, Id mem_space, Id file_space, void* buf);
int Read(Id ds, Id mem_type, Id mem_space, Id file_space, void* buf);

// Silences HDF5's automatic error stack printing (errors become Status).
void SilenceErrors();
// Creates a file for writing (truncating), without object timestamps.
Status CreateFile(const std::string& path, Handle* file);
Status OpenFileReadOnly(const std::string& path, Handle* file);
// Opens `name` (may contain '/'); error "<file>: dataset '<name>' is missing".
Status OpenDataset(Id file, const std::string& file_name, const std::string& name, Handle* ds);
// Checks that a dataset has integer (or float, if allow_float) type and the
// given rank; returns its dims.
Status CheckDataset(Id ds, const std::string& file_name, const std::string& name, bool want_float, int rank,
                    std::vector<uint64_t>* dims);
// Refuses a non-empty dataset with nothing stored in the file (it would read
// as fill values: never written, or a damaged file).
Status CheckStored(Id ds, const std::string& file_name, const std::string& name);
// For a dataset loaded whole: CheckStored, and refuses one that declares far
// more bytes than it stores (> 2048:1, beyond deflate's limit) or > 2^40
// bytes, so memory and time follow the file's size.
Status CheckLoadable(Id ds, const std::string& file_name, const std::string& name, uint64_t elements,
                     uint64_t element_bytes);
// Reads elements [begin, begin + count) of a 1-D dataset into buf (converted
// to mem_type).
Status ReadRange1D(Id ds, Id mem_type, uint64_t begin, uint64_t count, void* buf,
                   const std::string& file_name, const std::string& name, ReadPlan* plan = nullptr);
}  // namespace h5

// How evtrack compresses the chunked datasets it writes (byte shuffle first
// for elements of more than one byte, then the codec; both optional filters:
// a chunk that does not shrink is stored as it is). h5_filters.h: AddCodec.
enum class H5Codec {
  kDeflate,  // zlib, built into every HDF5 (h5py, MATLAB, h5dump read it)
  kLz4,      // filter 32004, registered by evtrack: decodes several times faster
};

// Streaming writer: Append in time order, then Close (which writes ms_to_idx).
class H5EventWriter {
 public:
  H5EventWriter() = default;
  ~H5EventWriter();
  // t_offset_us: absolute time (us) of t = 0; every event must have
  // t_ns >= t_offset_us * 1000 and t < t_offset + 2^32 us (~71 min).
  Status Open(const std::string& path, int64_t t_offset_us, H5Codec codec = H5Codec::kDeflate);
  // Events must be time-sorted and not earlier than the previous batch.
  Status Append(const EventView& events);
  Status Close();
  uint64_t size() const { return n_; }
  const EventCounts& counts() const { return counts_; }

 private:
  Status Flush();
  std::string path_;
  h5::Handle file_, dx_, dy_, dt_, dp_;
  int64_t t_offset_us_ = 0;
  uint64_t n_ = 0;
  int64_t last_t_us_ = 0;
  EventCounts counts_;
  std::vector<uint16_t> bx_, by_;
  std::vector<uint32_t> bt_;
  std::vector<uint8_t> bp_;
  std::vector<uint64_t> ms_to_idx_;
  bool open_ = false;
};

// Writes a whole stream; t_offset = first event's microsecond (0 if empty)
// unless t_offset_us >= 0 is given.
Status WriteH5Events(const std::string& path, const EventStream& events, int64_t t_offset_us = -1);

// Dataset names of an event file: DSEC's by default (also TUM-VIE's, which
// has no t_offset); M3ED: "prophesee/left/x" ..., index "prophesee/left/
// ms_map_idx". An empty ms_to_idx / t_offset name: not used (t_offset 0).
struct H5EventLayout {
  std::string x = "events/x", y = "events/y", t = "events/t", p = "events/p";
  std::string ms_to_idx = "ms_to_idx", t_offset = "t_offset";
};

// Reader for DSEC-layout files, delivering events in slices.
class H5EventReader : public EventSource {
 public:
  static Status Open(const std::string& path, std::unique_ptr<H5EventReader>* out) {
    return Open(path, H5EventLayout(), out);
  }
  static Status Open(const std::string& path, const H5EventLayout& layout,
                     std::unique_ptr<H5EventReader>* out);

  Status ReadUntil(int64_t t_end_ns, EventStream* out) override;
  bool Done() const override { return cursor_ >= n_; }
  Status PeekNextTime(bool* has, int64_t* t_ns) override;

  uint64_t size() const { return n_; }
  // Times of the first / last event (t_offset if empty).
  int64_t t_begin_ns() const { return t_first_ns_; }
  int64_t t_end_ns() const { return t_last_ns_; }
  int64_t t_offset_us() const { return t_offset_us_; }
  bool has_ms_to_idx() const { return !ms_to_idx_.empty(); }
  // Moves the cursor to the first event with t_ns >= t (uses ms_to_idx).
  Status Seek(int64_t t_ns);
  // Reads events [begin, end) by index.
  Status ReadIndexRange(uint64_t begin, uint64_t end, EventStream* out);
  // Counts polarities by reading events/p in chunks.
  Status CountPolarities(EventCounts* counts);
  const std::string& path() const { return path_; }

 private:
  H5EventReader() = default;
  // Index of the first event with t_us >= t_us_query (binary search over the
  // file, narrowed by ms_to_idx).
  Status LowerBound(int64_t t_us_rel, uint64_t* idx);
  Status ReadT(uint64_t i, int64_t* t_us_rel);
  // events/t [begin, begin + count) as int64 (unchecked).
  Status ReadTimes(uint64_t begin, uint64_t count, int64_t* t_us_rel);
  Status CheckT(uint64_t i, int64_t t_us_rel) const;
  // Reads [begin, end), checking order against and updating *last_t_rel.
  Status ReadRange(uint64_t begin, uint64_t end, int64_t* last_t_rel, EventStream* out);

  std::string path_;
  H5EventLayout layout_;
  h5::Handle file_, dx_, dy_, dt_, dp_;
  h5::ReadPlan plan_[4];  // x, y, t, p
  uint64_t n_ = 0;
  uint64_t cursor_ = 0;
  int64_t last_t_rel_ = INT64_MIN;  // of the last event ReadUntil delivered
  int64_t t_offset_us_ = 0;
  int64_t t_first_ns_ = 0, t_last_ns_ = 0;
  std::vector<uint64_t> ms_to_idx_;
  bool t_u32_ = false;  // events/t stored as u32: read natively
  std::vector<int64_t> tbuf_;
  std::vector<uint32_t> t32buf_;
  std::vector<uint16_t> xbuf_, ybuf_;
  std::vector<uint8_t> pbuf_;
};

// Wraps a reader so that every delivered event is checked against the sensor
// size: a pixel outside width x height is an error naming the file and the
// element (a damaged file must not hand out-of-image pixels to consumers).
std::unique_ptr<EventSource> CheckPixels(std::unique_ptr<H5EventReader> reader, int width, int height);

}  // namespace evtrack
