#pragma once
// Streaming decoder of Prophesee's event encodings (docs.prophesee.ai, "Data
// Encoding Formats"), all little endian, type in the 4 most significant bits:
//
// EVT 2.0 (32-bit words):
//   0x0 CD_OFF / 0x1 CD_ON   bits 27..22 time low (6 bits), 21..11 x, 10..0 y
//   0x8 EVT_TIME_HIGH        bits 27..0 = time >> 6
//   0xA EXT_TRIGGER          bits 27..22 time low, 12..8 channel, 0 value
//   0xE OTHERS, 0xF CONTINUED: counted and skipped
// EVT 2.1 (64-bit words, the same fields shifted up by 32, plus a mask):
//   0x0 EVT_NEG / 0x1 EVT_POS bits 59..54 time low, 53..43 x (a multiple of
//                            32), 42..32 y, 31..0 valid mask: an event at
//                            x + i for every set bit i
//   0x8 EVT_TIME_HIGH bits 59..32; 0xA EXT_TRIGGER bits 59..54 time low,
//   44..40 channel, 32 value; 0xE, 0xF skipped.
//   Word order: kEvt21 reads each word as one little-endian uint64
//   ("% endianness little", the default); kEvt21Legacy as two little-endian
//   uint32 halves, the one holding bits 63..32 first (IMX636 sensors;
//   "% endianness legacy").
// EVT 3.0 (16-bit words):
//   0x0 EVT_ADDR_Y   y = bits 10..0 (bit 11: master/slave, ignored)
//   0x2 EVT_ADDR_X   one event at x = bits 10..0, polarity bit 11
//   0x3 VECT_BASE_X  base x = bits 10..0, polarity bit 11
//   0x4 VECT_12 / 0x5 VECT_8  events at base + i for each set bit i of bits
//                    11..0 / 7..0; base += 12 / 8
//   0x6 EVT_TIME_LOW bits 11..0 of the 24-bit microsecond time
//   0x8 EVT_TIME_HIGH bits 23..12; a decrease by more than 10 steps is a 2^24 us
//                    rollover (as event_camera_codecs and the bag reader count it)
//   0xA EXT_TRIGGER  bits 11..8 channel, 0 value
//   0x7 CONTINUED_4, 0xE OTHERS, 0xF CONTINUED_12: counted and skipped
// EVT 2.0 / 2.1 time high rolls over after 2^34 us; a decrease by more than
// half that range counts a rollover.
//
// Every other type (reserved) is counted in stats().unknown_words, with the
// byte offset of the first one; it is never fatal. Change-detection (CD)
// events before the first time-high word have no time and are skipped
// (counted); events outside width x height are dropped (counted). Times are
// t_ns = t_us * 1000 on the sensor clock. The decoder keeps its state (time,
// y, vector base) between calls, so a stream may be fed in chunks of any size.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/events.h"

namespace evtrack {

enum class EvtEncoding { kEvt2, kEvt21, kEvt21Legacy, kEvt3 };
const char* EvtEncodingName(EvtEncoding e);  // "evt2", "evt2.1", "evt2.1-legacy", "evt3"
size_t EvtWordBytes(EvtEncoding e);          // 4, 8, 8, 2

struct EvtTrigger {
  int64_t t_ns = 0;
  uint8_t channel = 0;
  uint8_t value = 0;
};

struct EvtDecodeStats {
  uint64_t cd_events = 0;           // delivered change-detection events
  uint64_t positive = 0;            // of which ON
  uint64_t triggers = 0;            // EXT_TRIGGER words (with a time)
  uint64_t no_time = 0;             // CD events / triggers before the first time-high word (skipped)
  uint64_t out_of_geometry = 0;     // CD events outside width x height (dropped)
  uint64_t unknown_words = 0;       // words of a reserved type
  int64_t first_unknown_byte = -1;  // stream byte offset of the first one (-1: none)
  uint64_t other_words = 0;         // OTHERS / CONTINUED words
  uint64_t rollovers = 0;           // time-high rollovers
};

class EvtDecoder {
 public:
  // width/height: sensor size (events outside are dropped), at most 2048.
  EvtDecoder(EvtEncoding encoding, int width, int height);

  // Decodes every whole word of bytes[0, size) and returns the number of
  // bytes used (size rounded down to whole words; the caller keeps the rest
  // for the next call). Events are appended to *out in stream order;
  // triggers to *triggers unless it is null (then only counted). `out` may be
  // null to count only.
  size_t Decode(const uint8_t* bytes, size_t size, EventStream* out, std::vector<EvtTrigger>* triggers);

  EvtEncoding encoding() const { return encoding_; }
  const EvtDecodeStats& stats() const { return stats_; }
  uint64_t bytes_decoded() const { return bytes_decoded_; }
  bool has_time() const { return has_time_; }
  // The current time base [us] (0 before the first time word).
  int64_t time_us() const;

 private:
  template <bool kStore>
  size_t DecodeEvt3(const uint16_t* w, size_t n, size_t word0);
  template <bool kStore>
  size_t DecodeEvt2(const uint8_t* bytes, size_t n, size_t word0);
  template <bool kStore>
  size_t DecodeEvt21(const uint8_t* bytes, size_t n, size_t word0);
  void Unknown(size_t word_index);
  // EVT 2.0 / 2.1 words other than CD events (fields in EVT 2.0's layout).
  void Evt2OtherWord(uint32_t type, uint32_t high, unsigned ts_low, unsigned channel, unsigned value,
                     size_t word_index, int64_t* high_us);
  void Trigger(int64_t t_us, unsigned channel, unsigned value);

  EvtEncoding encoding_;
  uint32_t width_, height_;
  EvtDecodeStats stats_;
  uint64_t bytes_decoded_ = 0;
  std::vector<EvtTrigger>* triggers_ = nullptr;
  // Shared time state: epoch (rollovers * range) + high part.
  bool has_time_ = false;
  int64_t epoch_us_ = 0;
  uint32_t time_high_ = 0;  // EVT2/2.1: bits 33..6 >> 6; EVT3: bits 23..12 >> 12
  uint32_t time_low_ = 0;   // EVT3 only
  // EVT3 state.
  uint16_t y_ = 0, base_x_ = 0;
  uint8_t vect_pol_ = 0;
  // Scratch SoA for one block of words.
  std::vector<uint16_t> sx_, sy_;
  std::vector<int64_t> st_;
  std::vector<uint8_t> sp_;
  std::vector<uint16_t> w16_;  // EVT3 words of one block (aligned copy)
};

// Encoders for time-sorted events with t in whole microseconds (fixtures,
// benchmarks, writing RAW files): time-high words on change; EVT 2.1 groups
// same-time, same-row, same-polarity events of one 32-pixel block into one
// vector word. (EVT 3.0: EncodeEvt3 in core/io/ros_msgs.h.)
void EncodeEvt2(const EventView& events, std::vector<uint8_t>* out);
void EncodeEvt21(const EventView& events, bool legacy, std::vector<uint8_t>* out);

}  // namespace evtrack
