#include "core/io/prophesee_evt.h"

#include <glog/logging.h>

#include <algorithm>
#include <cstring>

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "prophesee_evt.cc reads little-endian words with memcpy: port it to big-endian hosts"
#endif

namespace evtrack {

namespace {

// Words decoded per block; the scratch holds the most events a block can give.
constexpr size_t kBlockWords = 4096;

size_t MaxEventsPerWord(EvtEncoding e) {
  switch (e) {
    case EvtEncoding::kEvt2:
      return 1;
    case EvtEncoding::kEvt21:
    case EvtEncoding::kEvt21Legacy:
      return 32;
    case EvtEncoding::kEvt3:
      return 12;
  }
  return 32;
}

// EVT 2.x time high: 28 bits of (time >> 6).
constexpr uint32_t kEvt2HighBits = 28;
constexpr int64_t kEvt2RangeUs = int64_t{1} << (kEvt2HighBits + 6);
// EVT 3 time: 24 bits.
constexpr int64_t kEvt3RangeUs = int64_t{1} << 24;

inline uint32_t LoadU32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
inline uint64_t LoadU64(const uint8_t* p) {
  uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}

}  // namespace

const char* EvtEncodingName(EvtEncoding e) {
  switch (e) {
    case EvtEncoding::kEvt2:
      return "evt2";
    case EvtEncoding::kEvt21:
      return "evt2.1";
    case EvtEncoding::kEvt21Legacy:
      return "evt2.1-legacy";
    case EvtEncoding::kEvt3:
      return "evt3";
  }
  return "?";
}

size_t EvtWordBytes(EvtEncoding e) {
  switch (e) {
    case EvtEncoding::kEvt2:
      return 4;
    case EvtEncoding::kEvt21:
    case EvtEncoding::kEvt21Legacy:
      return 8;
    case EvtEncoding::kEvt3:
      return 2;
  }
  return 1;
}

EvtDecoder::EvtDecoder(EvtEncoding encoding, int width, int height)
    : encoding_(encoding), width_(static_cast<uint32_t>(width)), height_(static_cast<uint32_t>(height)) {
  CHECK(width > 0 && width <= 2048 && height > 0 && height <= 2048) << width << " x " << height;
  const size_t cap = kBlockWords * MaxEventsPerWord(encoding);
  sx_.resize(cap);
  sy_.resize(cap);
  st_.resize(cap);
  sp_.resize(cap);
}

int64_t EvtDecoder::time_us() const {
  if (encoding_ == EvtEncoding::kEvt3) return epoch_us_ + (int64_t{time_high_} << 12) + time_low_;
  return epoch_us_ + (int64_t{time_high_} << 6);
}

void EvtDecoder::Unknown(size_t word_index) {
  if (stats_.unknown_words++ == 0)
    stats_.first_unknown_byte = static_cast<int64_t>(bytes_decoded_ + word_index * EvtWordBytes(encoding_));
}

void EvtDecoder::Trigger(int64_t t_us, unsigned channel, unsigned value) {
  ++stats_.triggers;
  if (triggers_)
    triggers_->push_back(EvtTrigger{t_us * 1000, static_cast<uint8_t>(channel), static_cast<uint8_t>(value)});
}

template <bool kStore>
size_t EvtDecoder::DecodeEvt3(const uint16_t* w, size_t n, size_t word0) {
  uint16_t* X = sx_.data();
  uint16_t* Y = sy_.data();
  int64_t* T = st_.data();
  uint8_t* P = sp_.data();
  size_t k = 0;
  uint64_t pos = 0;
  int64_t t_ns = (epoch_us_ + (int64_t{time_high_} << 12) + time_low_) * 1000;
  for (size_t i = 0; i < n; ++i) {
    const uint16_t v = w[i];
    switch (v >> 12) {
      case 0x0:
        y_ = v & 0x7FF;
        break;
      case 0x2: {
        if (!has_time_) {
          ++stats_.no_time;
          break;
        }
        const uint16_t x = v & 0x7FF;
        const uint8_t p = (v >> 11) & 1;
        if (x < width_ && y_ < height_) {
          if (kStore) X[k] = x, Y[k] = y_, T[k] = t_ns, P[k] = p;
          ++k;
          pos += p;
        } else {
          ++stats_.out_of_geometry;
        }
        break;
      }
      case 0x3:
        base_x_ = v & 0x7FF;
        vect_pol_ = (v >> 11) & 1;
        break;
      case 0x4:
      case 0x5: {
        const unsigned bits = (v >> 12) == 0x4 ? 12 : 8;
        uint32_t mask = v & ((1u << bits) - 1);
        if (!has_time_) {
          stats_.no_time += static_cast<uint64_t>(__builtin_popcount(mask));
        } else if (y_ < height_ && base_x_ + bits <= width_) {
          const uint16_t base = base_x_, y = y_;
          const uint8_t p = vect_pol_;
          const size_t k0 = k;
          while (mask) {
            const unsigned b = static_cast<unsigned>(__builtin_ctz(mask));
            if (kStore) X[k] = static_cast<uint16_t>(base + b), Y[k] = y, T[k] = t_ns, P[k] = p;
            ++k;
            mask &= mask - 1;
          }
          pos += p * (k - k0);
        } else {
          while (mask) {
            const unsigned b = static_cast<unsigned>(__builtin_ctz(mask));
            mask &= mask - 1;
            const unsigned x = base_x_ + b;
            if (x < width_ && y_ < height_) {
              if (kStore) X[k] = static_cast<uint16_t>(x), Y[k] = y_, T[k] = t_ns, P[k] = vect_pol_;
              ++k;
              pos += vect_pol_;
            } else {
              ++stats_.out_of_geometry;
            }
          }
        }
        base_x_ = static_cast<uint16_t>(base_x_ + bits);
        break;
      }
      case 0x6:
        time_low_ = v & 0xFFF;
        t_ns = (epoch_us_ + (int64_t{time_high_} << 12) + time_low_) * 1000;
        break;
      case 0x8: {
        const uint32_t high = v & 0xFFF;
        if (has_time_ && high < time_high_ && time_high_ - high > 10) {
          epoch_us_ += kEvt3RangeUs;
          ++stats_.rollovers;
        }
        time_high_ = high;
        has_time_ = true;
        t_ns = (epoch_us_ + (int64_t{time_high_} << 12) + time_low_) * 1000;
        break;
      }
      case 0xA:
        if (has_time_)
          Trigger(t_ns / 1000, (v >> 8) & 0xF, v & 1);
        else
          ++stats_.no_time;
        break;
      case 0x7:
      case 0xE:
      case 0xF:
        ++stats_.other_words;
        break;
      default:
        Unknown(word0 + i);
    }
  }
  stats_.cd_events += k;
  stats_.positive += pos;
  return k;
}

void EvtDecoder::Evt2OtherWord(uint32_t type, uint32_t high, unsigned ts_low, unsigned channel,
                               unsigned value, size_t word_index, int64_t* high_us) {
  switch (type) {
    case 0x8:
      if (has_time_ && high < time_high_ && time_high_ - high > (1u << (kEvt2HighBits - 1))) {
        epoch_us_ += kEvt2RangeUs;
        ++stats_.rollovers;
      }
      time_high_ = high;
      has_time_ = true;
      *high_us = epoch_us_ + (int64_t{time_high_} << 6);
      break;
    case 0xA:
      if (has_time_)
        Trigger(*high_us + ts_low, channel, value);
      else
        ++stats_.no_time;
      break;
    case 0xE:
    case 0xF:
      ++stats_.other_words;
      break;
    default:
      Unknown(word_index);
  }
}

template <bool kStore>
size_t EvtDecoder::DecodeEvt2(const uint8_t* bytes, size_t n, size_t word0) {
  uint16_t* X = sx_.data();
  uint16_t* Y = sy_.data();
  int64_t* T = st_.data();
  uint8_t* P = sp_.data();
  size_t k = 0;
  uint64_t pos = 0;
  int64_t high_us = epoch_us_ + (int64_t{time_high_} << 6);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t v = LoadU32(bytes + 4 * i);
    const uint32_t type = v >> 28;
    if (type <= 0x1) {
      if (!has_time_) {
        ++stats_.no_time;
        continue;
      }
      const uint16_t x = (v >> 11) & 0x7FF, y = v & 0x7FF;
      if (x < width_ && y < height_) {
        if (kStore) X[k] = x, Y[k] = y, T[k] = (high_us + ((v >> 22) & 0x3F)) * 1000, P[k] = type;
        ++k;
        pos += type;
      } else {
        ++stats_.out_of_geometry;
      }
      continue;
    }
    Evt2OtherWord(type, v & 0x0FFFFFFF, (v >> 22) & 0x3F, (v >> 8) & 0x1F, v & 1, word0 + i, &high_us);
  }
  stats_.cd_events += k;
  stats_.positive += pos;
  return k;
}

template <bool kStore>
size_t EvtDecoder::DecodeEvt21(const uint8_t* bytes, size_t n, size_t word0) {
  uint16_t* X = sx_.data();
  uint16_t* Y = sy_.data();
  int64_t* T = st_.data();
  uint8_t* P = sp_.data();
  size_t k = 0;
  uint64_t pos = 0;
  const bool legacy = encoding_ == EvtEncoding::kEvt21Legacy;
  int64_t high_us = epoch_us_ + (int64_t{time_high_} << 6);
  for (size_t i = 0; i < n; ++i) {
    const uint64_t v = legacy ? (uint64_t{LoadU32(bytes + 8 * i)} << 32) | LoadU32(bytes + 8 * i + 4)
                              : LoadU64(bytes + 8 * i);
    const uint32_t type = static_cast<uint32_t>(v >> 60);
    if (type <= 0x1) {
      uint32_t mask = static_cast<uint32_t>(v);
      if (!has_time_) {
        stats_.no_time += static_cast<uint64_t>(__builtin_popcount(mask));
        continue;
      }
      const uint32_t base = (v >> 43) & 0x7FF, y = (v >> 32) & 0x7FF;
      const int64_t t = (high_us + static_cast<int64_t>((v >> 54) & 0x3F)) * 1000;
      const uint8_t p = static_cast<uint8_t>(type);
      const size_t k0 = k;
      if (y < height_ && base + 32 <= width_) {
        while (mask) {
          const unsigned b = static_cast<unsigned>(__builtin_ctz(mask));
          if (kStore)
            X[k] = static_cast<uint16_t>(base + b), Y[k] = static_cast<uint16_t>(y), T[k] = t, P[k] = p;
          ++k;
          mask &= mask - 1;
        }
      } else {
        while (mask) {
          const unsigned b = static_cast<unsigned>(__builtin_ctz(mask));
          mask &= mask - 1;
          if (base + b < width_ && y < height_) {
            if (kStore)
              X[k] = static_cast<uint16_t>(base + b), Y[k] = static_cast<uint16_t>(y), T[k] = t, P[k] = p;
            ++k;
          } else {
            ++stats_.out_of_geometry;
          }
        }
      }
      pos += p * (k - k0);
      continue;
    }
    const uint32_t hi = static_cast<uint32_t>(v >> 32);  // EVT 2.0's word layout
    Evt2OtherWord(type, hi & 0x0FFFFFFF, (hi >> 22) & 0x3F, (hi >> 8) & 0x1F, hi & 1, word0 + i, &high_us);
  }
  stats_.cd_events += k;
  stats_.positive += pos;
  return k;
}

size_t EvtDecoder::Decode(const uint8_t* bytes, size_t size, EventStream* out,
                          std::vector<EvtTrigger>* triggers) {
  triggers_ = triggers;
  const size_t wb = EvtWordBytes(encoding_);
  const size_t words = size / wb;
  const uint64_t start = bytes_decoded_;
  for (size_t w0 = 0; w0 < words; w0 += kBlockWords) {
    const size_t n = std::min(kBlockWords, words - w0);
    const uint8_t* b = bytes + w0 * wb;
    size_t k = 0;
    switch (encoding_) {
      case EvtEncoding::kEvt3: {
        w16_.resize(kBlockWords);
        std::memcpy(w16_.data(), b, 2 * n);
        const uint16_t* w = w16_.data();
        k = out ? DecodeEvt3<true>(w, n, w0) : DecodeEvt3<false>(w, n, w0);
        break;
      }
      case EvtEncoding::kEvt2:
        k = out ? DecodeEvt2<true>(b, n, w0) : DecodeEvt2<false>(b, n, w0);
        break;
      case EvtEncoding::kEvt21:
      case EvtEncoding::kEvt21Legacy:
        k = out ? DecodeEvt21<true>(b, n, w0) : DecodeEvt21<false>(b, n, w0);
        break;
    }
    if (out && k > 0) {
      EventView view;
      view.x = sx_.data();
      view.y = sy_.data();
      view.t_ns = st_.data();
      view.polarity = sp_.data();
      view.size = k;
      out->Append(view);
    }
  }
  bytes_decoded_ = start + words * wb;
  triggers_ = nullptr;
  return words * wb;
}

namespace {
void PutU32(std::vector<uint8_t>* o, uint32_t v) {
  for (int i = 0; i < 4; ++i) o->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
}  // namespace

void EncodeEvt2(const EventView& ev, std::vector<uint8_t>* o) {
  int64_t last_high = -1;
  for (size_t i = 0; i < ev.size; ++i) {
    const int64_t t_us = ev.t_ns[i] / 1000;
    const int64_t high = (t_us >> 6) & 0x0FFFFFFF;
    if (high != last_high) PutU32(o, 0x80000000u | static_cast<uint32_t>(high));
    last_high = high;
    PutU32(o, (static_cast<uint32_t>(ev.polarity[i] ? 1 : 0) << 28) |
                  (static_cast<uint32_t>(t_us & 0x3F) << 22) |
                  (static_cast<uint32_t>(ev.x[i] & 0x7FF) << 11) | (ev.y[i] & 0x7FFu));
  }
}

void EncodeEvt21(const EventView& ev, bool legacy, std::vector<uint8_t>* o) {
  auto put = [&](uint64_t w) {
    if (legacy) {
      PutU32(o, static_cast<uint32_t>(w >> 32));
      PutU32(o, static_cast<uint32_t>(w));
    } else {
      PutU32(o, static_cast<uint32_t>(w));
      PutU32(o, static_cast<uint32_t>(w >> 32));
    }
  };
  int64_t last_high = -1;
  size_t i = 0;
  while (i < ev.size) {
    const int64_t t_us = ev.t_ns[i] / 1000;
    const int64_t high = (t_us >> 6) & 0x0FFFFFFF;
    if (high != last_high) put((uint64_t{0x8} << 60) | (static_cast<uint64_t>(high) << 32));
    last_high = high;
    const uint32_t base = ev.x[i] & ~31u;
    uint32_t mask = 0;
    size_t j = i;
    while (j < ev.size && ev.t_ns[j] == ev.t_ns[i] && ev.y[j] == ev.y[i] &&
           ev.polarity[j] == ev.polarity[i] && (ev.x[j] & ~31u) == base && !(mask & (1u << (ev.x[j] - base))))
      mask |= 1u << (ev.x[j++] - base);
    put((static_cast<uint64_t>(ev.polarity[i] ? 1 : 0) << 60) | (static_cast<uint64_t>(t_us & 0x3F) << 54) |
        (static_cast<uint64_t>(base) << 43) | (static_cast<uint64_t>(ev.y[i] & 0x7FF) << 32) | mask);
    i = j;
  }
}

}  // namespace evtrack
