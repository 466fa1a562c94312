#pragma once
// Prophesee RAW files (Metavision `.raw`) behind the Sequence interface.
//
// Layout: an ASCII header of lines "% key value" (read up to a "% end" line
// or the first byte that is not '%'), then the event words of one sensor in
// EVT 2.0, 2.1 or 3.0 (core/io/prophesee_evt.h).
//  * Encoding: "% format EVT3;height=720;width=1280" (EVT2, EVT21, EVT3; an
//    "endianness=legacy" option or a "% endianness legacy" line selects the
//    legacy EVT 2.1 word order), else "% evt 2.0|2.1|3.0".
//  * Sensor size: "% geometry WxH", else the format's width/height, else
//    "% width" / "% height" lines, else the sensor named by "% plugin_name"
//    or "% sensor_generation" (Gen4 / Gen4.1 / IMX636 / IMX646 1280 x 720,
//    Gen3 / Gen3.1 640 x 480, GenX320 / IMX8 320 x 320), else the dataset
//    config's sensor.width/height; none of these is an error.
// The file is read in chunks (never whole): opening scans it once for the
// time range, the event counts and the decoder remarks (reported by `info`),
// and cursors decode it again chunk by chunk. Times are the sensor clock in
// ns (t_us * 1000). Events come out in time order: a chunk that goes back in
// time is sorted, and events older than what was already delivered get the
// last delivered time (counted as late). A RAW file holds one camera: the
// sequence is monocular; calibration from the dataset config (e.g. a Kalibr
// camchain with calibration.file), else uncalibrated (info works; convert to
// the project's format needs a calibration).
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/io/dataset_config.h"
#include "core/io/prophesee_evt.h"
#include "core/io/sequence.h"

namespace evtrack {

struct PropheseeRawHeader {
  EvtEncoding encoding = EvtEncoding::kEvt3;
  int width = 0, height = 0;
  std::string geometry_from;  // which line gave the size ("geometry", "plugin_name ...", ...)
  uint64_t data_offset = 0;   // first byte of the event words
  std::vector<std::pair<std::string, std::string>> fields;  // in file order, keys lowercased
  std::string Field(const std::string& key) const;          // "" if absent
};

// fallback_width/height: the size to use when the header names none (0: none).
// Errors name the file and the byte offset (a header line with no end, no
// encoding line, an unsupported encoding, no known sensor size).
Status ReadPropheseeRawHeader(const std::string& path, int fallback_width, int fallback_height,
                              PropheseeRawHeader* out);
// True for a file that starts with a '%' header naming an EVT encoding (or
// any file named *.raw that starts with '%').
bool IsPropheseeRawFile(const std::string& path);

// Cursor over a RAW file's events.
class PropheseeRawReader : public EventSource {
 public:
  static Status Open(const std::string& path, const PropheseeRawHeader& header,
                     std::unique_ptr<PropheseeRawReader>* out);
  ~PropheseeRawReader() override;

  Status ReadUntil(int64_t t_end_ns, EventStream* out) override;
  bool Done() const override { return eof_ && head_ == pending_.size(); }
  Status PeekNextTime(bool* has, int64_t* t_ns) override;

  // Decodes the next chunk of the file (in stream order, unsorted), appending
  // to *out and, unless null, the triggers to *triggers. *eof once the file
  // is consumed.
  Status ReadChunk(EventStream* out, std::vector<EvtTrigger>* triggers, bool* eof);
  const EvtDecoder& decoder() const { return decoder_; }
  // Bytes of an incomplete last word (known once the end is reached).
  uint64_t trailing_bytes() const { return trailing_bytes_; }
  uint64_t late_events() const { return late_; }
  void set_chunk_bytes(size_t n) { chunk_bytes_ = n; }

 private:
  PropheseeRawReader(const std::string& path, const PropheseeRawHeader& header);
  std::string path_;
  PropheseeRawHeader header_;
  std::FILE* file_ = nullptr;
  EvtDecoder decoder_;
  size_t chunk_bytes_ = 256 << 10;
  std::vector<uint8_t> buf_;
  size_t carry_ = 0;  // undecoded bytes at the front of buf_
  bool file_eof_ = false, eof_ = false;
  uint64_t trailing_bytes_ = 0;
  EventStream pending_;
  size_t head_ = 0;
  int64_t last_delivered_ns_ = INT64_MIN;
  uint64_t late_ = 0;
};

// What one pass over a RAW file finds.
struct PropheseeRawSummary {
  EvtDecodeStats stats;
  int64_t t_first_ns = 0, t_last_ns = 0;  // of CD events (0 if none)
  uint64_t unsorted_events = 0;           // CD events earlier than one before them
  uint64_t trailing_bytes = 0;
  uint64_t file_bytes = 0;
  // Human-readable remarks (empty for a clean file), each naming the file.
  std::vector<std::string> Notes(const std::string& path, const PropheseeRawHeader& header) const;
};
Status ScanPropheseeRaw(const std::string& path, const PropheseeRawHeader& header, PropheseeRawSummary* out);

Status OpenPropheseeRawSequence(const std::string& path, const DatasetConfig& config,
                                std::unique_ptr<Sequence>* out);
void RegisterPropheseeRawFormat();

}  // namespace evtrack
