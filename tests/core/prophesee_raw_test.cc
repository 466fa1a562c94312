// Prophesee RAW: the EVT 2.0 / 2.1 / 3.0 decoders against hand-written words
// (every word type), the '%' header, chunked streaming, damaged files.
#include "core/io/prophesee_raw.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/io/prophesee_evt.h"
#include "core/io/ros_msgs.h"
#include "core/io/sequence.h"

namespace evtrack {
namespace {

struct Bytes {
  std::vector<uint8_t> b;
  void U16(uint16_t v) {
    b.push_back(v & 0xFF);
    b.push_back(v >> 8);
  }
  void U32(uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back((v >> (8 * i)) & 0xFF);
  }
  void U64(uint64_t v, bool legacy = false) {
    if (legacy) {
      U32(static_cast<uint32_t>(v >> 32));
      U32(static_cast<uint32_t>(v));
    } else {
      for (int i = 0; i < 8; ++i) b.push_back((v >> (8 * i)) & 0xFF);
    }
  }
};

std::string TmpPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/evtrack_raw_" + name;
}

std::string WriteFile(const std::string& name, const std::string& header, const std::vector<uint8_t>& data) {
  const std::string path = TmpPath(name);
  std::ofstream f(path, std::ios::binary);
  f << header;
  f.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  return path;
}

void ExpectEvent(const EventStream& s, size_t i, int x, int y, int64_t t_us, int p) {
  ASSERT_LT(i, s.size());
  EXPECT_EQ(s[i].x, x) << "event " << i;
  EXPECT_EQ(s[i].y, y) << "event " << i;
  EXPECT_EQ(s[i].t_ns, t_us * 1000) << "event " << i;
  EXPECT_EQ(s[i].polarity, p) << "event " << i;
}

// EVT 3.0: every word type, a rollover, geometry drops.
std::vector<uint8_t> Evt3Fixture() {
  Bytes w;
  w.U16(0x2005);  // ADDR_X before any time: skipped (no time)
  w.U16(0x8001);  // TIME_HIGH 1 -> 4096 us
  w.U16(0x6010);  // TIME_LOW 0x10 -> 4112 us
  w.U16(0x0807);  // ADDR_Y 7 (system-type bit set: ignored)
  w.U16(0x2805);  // ADDR_X x 5, ON
  w.U16(0x300A);  // VECT_BASE_X 10, OFF
  w.U16(0x4805);  // VECT_12 bits 0, 2, 11 -> x 10, 12, 21; base 22
  w.U16(0x5081);  // VECT_8 bits 0, 7 -> x 22, 29; base 30
  w.U16(0x7003);  // CONTINUED_4
  w.U16(0xA101);  // EXT_TRIGGER channel 1, value 1
  w.U16(0xE000);  // OTHERS
  w.U16(0xF123);  // CONTINUED_12
  w.U16(0x1234);  // reserved type 0x1: unknown (word 12, byte 24)
  w.U16(0x9000);  // reserved type 0x9: unknown
  w.U16(0x6020);  // TIME_LOW 0x20 -> 4128 us
  w.U16(0x2003);  // x 3, OFF
  w.U16(0x8FFF);  // TIME_HIGH 4095 -> 16773152 us
  w.U16(0x2001);  // x 1, OFF
  w.U16(0x8000);  // TIME_HIGH 0: rollover -> 16777216 + 32 us
  w.U16(0x6000);  // TIME_LOW 0 -> 16777216 us
  w.U16(0x2802);  // x 2, ON
  w.U16(0x01FF);  // ADDR_Y 511 (outside 640 x 480)
  w.U16(0x2001);  // dropped
  w.U16(0x3270);  // VECT_BASE_X 624 OFF, y still 511
  w.U16(0x5001);  // dropped (y)
  w.U16(0x0000);  // ADDR_Y 0
  w.U16(0x3A7C);  // VECT_BASE_X 636 ON
  w.U16(0x4011);  // bits 0, 4 -> x 636 kept, 640 dropped
  return w.b;
}

void ExpectEvt3Fixture(const EventStream& s, const EvtDecodeStats& st) {
  ASSERT_EQ(s.size(), 10u);
  ExpectEvent(s, 0, 5, 7, 4112, 1);
  ExpectEvent(s, 1, 10, 7, 4112, 0);
  ExpectEvent(s, 2, 12, 7, 4112, 0);
  ExpectEvent(s, 3, 21, 7, 4112, 0);
  ExpectEvent(s, 4, 22, 7, 4112, 0);
  ExpectEvent(s, 5, 29, 7, 4112, 0);
  ExpectEvent(s, 6, 3, 7, 4128, 0);
  ExpectEvent(s, 7, 1, 7, (4095 << 12) + 0x20, 0);
  ExpectEvent(s, 8, 2, 7, 16777216, 1);
  ExpectEvent(s, 9, 636, 0, 16777216, 1);
  EXPECT_EQ(st.cd_events, 10u);
  EXPECT_EQ(st.positive, 3u);
  EXPECT_EQ(st.triggers, 1u);
  EXPECT_EQ(st.no_time, 1u);
  EXPECT_EQ(st.out_of_geometry, 3u);
  EXPECT_EQ(st.unknown_words, 2u);
  EXPECT_EQ(st.first_unknown_byte, 24);
  EXPECT_EQ(st.other_words, 3u);
  EXPECT_EQ(st.rollovers, 1u);
}

TEST(EvtDecoder, Evt3EveryWordType) {
  const std::vector<uint8_t> bytes = Evt3Fixture();
  EvtDecoder d(EvtEncoding::kEvt3, 640, 480);
  EventStream s;
  std::vector<EvtTrigger> trig;
  EXPECT_EQ(d.Decode(bytes.data(), bytes.size(), &s, &trig), bytes.size());
  ExpectEvt3Fixture(s, d.stats());
  ASSERT_EQ(trig.size(), 1u);
  EXPECT_EQ(trig[0].t_ns, 4112000);
  EXPECT_EQ(trig[0].channel, 1);
  EXPECT_EQ(trig[0].value, 1);
}

TEST(EvtDecoder, Evt3WordByWordEqualsWhole) {
  const std::vector<uint8_t> bytes = Evt3Fixture();
  EvtDecoder d(EvtEncoding::kEvt3, 640, 480);
  EventStream s;
  // Odd-sized pieces: the decoder takes whole words, the caller keeps the rest.
  size_t at = 0, carry = 0;
  std::vector<uint8_t> buf;
  while (at < bytes.size()) {
    const size_t n = std::min<size_t>(3, bytes.size() - at);
    buf.erase(buf.begin(), buf.end() - carry);
    buf.insert(buf.end(), bytes.begin() + at, bytes.begin() + at + n);
    at += n;
    const size_t used = d.Decode(buf.data(), buf.size(), &s, nullptr);
    carry = buf.size() - used;
  }
  EXPECT_EQ(carry, 0u);
  ExpectEvt3Fixture(s, d.stats());
}

TEST(EvtDecoder, CountOnlyGivesTheSameStats) {
  const std::vector<uint8_t> bytes = Evt3Fixture();
  EvtDecoder d(EvtEncoding::kEvt3, 640, 480);
  d.Decode(bytes.data(), bytes.size(), nullptr, nullptr);
  EXPECT_EQ(d.stats().cd_events, 10u);
  EXPECT_EQ(d.stats().positive, 3u);
  EXPECT_EQ(d.stats().out_of_geometry, 3u);
}

std::vector<uint8_t> Evt2Fixture() {
  Bytes w;
  w.U32(0x10000000u | (1 << 11) | 1);                     // CD_ON before time: skipped
  w.U32(0x80000010u);                                     // TIME_HIGH 16 -> 1024 us
  w.U32((5u << 22) | (100u << 11) | 200u);                // CD_OFF (100, 200) 1029 us
  w.U32(0x10000000u | (63u << 22) | (639u << 11) | 479);  // CD_ON (639, 479) 1087 us
  w.U32(0xA0000000u | (7u << 22) | (3u << 8) | 1);        // EXT_TRIGGER ch 3 value 1 at 1031 us
  w.U32(0xE0000000u);                                     // OTHERS
  w.U32(0xF0000000u);                                     // CONTINUED
  w.U32(0x30000000u);                                     // reserved: unknown (word 7, byte 28)
  w.U32(0x10000000u | (700u << 11) | 5);                  // x 700: outside 640 x 480
  w.U32(0x8FFFFFFFu);                                     // TIME_HIGH max
  w.U32(0x10000000u | (2u << 22) | (3u << 11) | 4);       // (3, 4) at (2^28 - 1) * 64 + 2
  w.U32(0x80000001u);                                     // rollover -> 2^34 + 64 us
  w.U32((1u << 22) | (1u << 11) | 1);                     // (1, 1) OFF at 2^34 + 65 us
  return w.b;
}

TEST(EvtDecoder, Evt2EveryWordType) {
  const std::vector<uint8_t> bytes = Evt2Fixture();
  EvtDecoder d(EvtEncoding::kEvt2, 640, 480);
  EventStream s;
  std::vector<EvtTrigger> trig;
  d.Decode(bytes.data(), bytes.size(), &s, &trig);
  ASSERT_EQ(s.size(), 4u);
  ExpectEvent(s, 0, 100, 200, 1029, 0);
  ExpectEvent(s, 1, 639, 479, 1087, 1);
  ExpectEvent(s, 2, 3, 4, ((int64_t{1} << 28) - 1) * 64 + 2, 1);
  ExpectEvent(s, 3, 1, 1, (int64_t{1} << 34) + 65, 0);
  ASSERT_EQ(trig.size(), 1u);
  EXPECT_EQ(trig[0].t_ns, 1031000);
  EXPECT_EQ(trig[0].channel, 3);
  EXPECT_EQ(trig[0].value, 1);
  const EvtDecodeStats& st = d.stats();
  EXPECT_EQ(st.no_time, 1u);
  EXPECT_EQ(st.out_of_geometry, 1u);
  EXPECT_EQ(st.unknown_words, 1u);
  EXPECT_EQ(st.first_unknown_byte, 28);
  EXPECT_EQ(st.other_words, 2u);
  EXPECT_EQ(st.rollovers, 1u);
  EXPECT_EQ(st.positive, 2u);
}

std::vector<uint8_t> Evt21Fixture(bool legacy) {
  Bytes w;
  w.U64((uint64_t{1} << 60) | (uint64_t{9} << 32) | 1, legacy);  // EVT_POS before time: skipped
  w.U64((uint64_t{0x8} << 60) | (uint64_t{2} << 32), legacy);    // TIME_HIGH 2 -> 128 us
  w.U64((uint64_t{1} << 60) | (uint64_t{3} << 54) | (uint64_t{32} << 43) | (uint64_t{9} << 32) | 0x80000001u,
        legacy);                                                        // ON at x 32 and 63, y 9, 131 us
  w.U64((uint64_t{608} << 43) | (uint64_t{479} << 32) | 0x3u, legacy);  // OFF at x 608, 609, y 479, 128 us
  w.U64((uint64_t{1} << 60) | (uint64_t{640} << 43) | 0x1u, legacy);    // x 640: dropped
  w.U64((uint64_t{1} << 60) | (uint64_t{1} << 54) | (uint64_t{608} << 43) | (uint64_t{2} << 32) | 0x80000000u,
        legacy);  // x 639 kept (base + 32 == width)
  w.U64((uint64_t{0xA} << 60) | (uint64_t{4} << 54) | (uint64_t{2} << 40) | (uint64_t{1} << 32),
        legacy);                                  // EXT_TRIGGER ch 2 value 1 at 132 us
  w.U64(uint64_t{0xE} << 60, legacy);             // OTHERS
  w.U64(uint64_t{0xF} << 60, legacy);             // CONTINUED
  w.U64((uint64_t{0x5} << 60) | 0x1234, legacy);  // reserved: unknown (word 9, byte 72)
  return w.b;
}

TEST(EvtDecoder, Evt21EveryWordTypeBothWordOrders) {
  for (bool legacy : {false, true}) {
    SCOPED_TRACE(legacy ? "legacy" : "little");
    const std::vector<uint8_t> bytes = Evt21Fixture(legacy);
    EvtDecoder d(legacy ? EvtEncoding::kEvt21Legacy : EvtEncoding::kEvt21, 640, 480);
    EventStream s;
    std::vector<EvtTrigger> trig;
    d.Decode(bytes.data(), bytes.size(), &s, &trig);
    ASSERT_EQ(s.size(), 5u);
    ExpectEvent(s, 0, 32, 9, 131, 1);
    ExpectEvent(s, 1, 63, 9, 131, 1);
    ExpectEvent(s, 2, 608, 479, 128, 0);
    ExpectEvent(s, 3, 609, 479, 128, 0);
    ExpectEvent(s, 4, 639, 2, 129, 1);
    ASSERT_EQ(trig.size(), 1u);
    EXPECT_EQ(trig[0].t_ns, 132000);
    EXPECT_EQ(trig[0].channel, 2);
    const EvtDecodeStats& st = d.stats();
    EXPECT_EQ(st.no_time, 1u);
    EXPECT_EQ(st.out_of_geometry, 1u);
    EXPECT_EQ(st.unknown_words, 1u);
    EXPECT_EQ(st.first_unknown_byte, 72);
    EXPECT_EQ(st.other_words, 2u);
    EXPECT_EQ(st.positive, 3u);
  }
}

// ---- RAW files

TEST(PropheseeRaw, HeaderVariants) {
  struct Case {
    std::string header;
    EvtEncoding enc;
    int w, h;
    std::string from;
  };
  const std::vector<Case> cases = {
      {"% evt 3.0\n% geometry 640x480\n% end\n", EvtEncoding::kEvt3, 640, 480, "geometry"},
      {"% camera_integrator_name Prophesee\n% format EVT3;height=720;width=1280\n% end\n", EvtEncoding::kEvt3,
       1280, 720, "format"},
      {"% Date 2019-01-01 10:00:00\n% evt 2.0\n% plugin_name hal_plugin_gen31_fx3\n", EvtEncoding::kEvt2, 640,
       480, "plugin_name hal_plugin_gen31_fx3"},
      {"% evt 3.0\n% plugin_name hal_plugin_imx636_evk4\n% end\n", EvtEncoding::kEvt3, 1280, 720,
       "plugin_name hal_plugin_imx636_evk4"},
      {"% evt 3.0\n% sensor_generation 4.1\n% end\n", EvtEncoding::kEvt3, 1280, 720, "sensor_generation 4.1"},
      {"% evt 2.1\n% endianness legacy\n% geometry 320x320\n% end\n", EvtEncoding::kEvt21Legacy, 320, 320,
       "geometry"},
      {"% format EVT21;endianness=little;height=480;width=640\n% end\n", EvtEncoding::kEvt21, 640, 480,
       "format"},
      {"% format EVT21;endianness=legacy;height=480;width=640\n% end\n", EvtEncoding::kEvt21Legacy, 640, 480,
       "format"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string path = WriteFile("hdr" + std::to_string(i) + ".raw", cases[i].header, {0x00, 0x80});
    PropheseeRawHeader h;
    const Status s = ReadPropheseeRawHeader(path, 0, 0, &h);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(h.encoding, cases[i].enc) << cases[i].header;
    EXPECT_EQ(h.width, cases[i].w) << cases[i].header;
    EXPECT_EQ(h.height, cases[i].h) << cases[i].header;
    EXPECT_EQ(h.geometry_from, cases[i].from) << cases[i].header;
    EXPECT_EQ(h.data_offset, cases[i].header.size());
    EXPECT_TRUE(IsPropheseeRawFile(path));
  }
}

TEST(PropheseeRaw, DamagedHeadersNameFileAndOffset) {
  PropheseeRawHeader h;
  std::string path = WriteFile("trunc.raw", "% evt 3.0\n% geom", {});
  Status s = ReadPropheseeRawHeader(path, 0, 0, &h);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path + ": truncated header"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("byte 10"), std::string::npos) << s.message();

  path = WriteFile("nogeom.raw", "% evt 3.0\n% end\n", {});
  s = ReadPropheseeRawHeader(path, 0, 0, &h);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("sensor.width"), std::string::npos) << s.message();
  ASSERT_TRUE(ReadPropheseeRawHeader(path, 346, 260, &h).ok());
  EXPECT_EQ(h.width, 346);
  EXPECT_EQ(h.geometry_from, "dataset config");

  path = WriteFile("evt4.raw", "% evt 4.0\n% geometry 640x480\n% end\n", {});
  s = ReadPropheseeRawHeader(path, 0, 0, &h);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("unsupported event encoding"), std::string::npos) << s.message();

  path = WriteFile("noenc.raw", "% geometry 640x480\n% end\n", {});
  s = ReadPropheseeRawHeader(path, 0, 0, &h);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no '% evt' or '% format'"), std::string::npos) << s.message();

  path = WriteFile("big.raw", "% evt 3.0\n% geometry 4096x480\n% end\n", {});
  EXPECT_FALSE(ReadPropheseeRawHeader(path, 0, 0, &h).ok());
}

TEST(PropheseeRaw, SequenceCountsNotesAndTruncatedWord) {
  const std::string header = "% evt 2.0\n% geometry 640x480\n% end\n";
  std::vector<uint8_t> data = Evt2Fixture();
  data.push_back(0x01);  // 3 bytes of a truncated last word
  data.push_back(0x02);
  data.push_back(0x03);
  const std::string path = WriteFile("evt2.raw", header, data);
  std::unique_ptr<Sequence> seq;
  const Status s = OpenSequence(path, SequenceOpenOptions(), &seq);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(seq->format(), "prophesee_raw");
  EXPECT_EQ(seq->rig().left.width, 640);
  EXPECT_EQ(seq->rig().left.height, 480);
  EXPECT_FALSE(seq->has_right());
  EXPECT_EQ(seq->trigger_count(), 1);
  EventCounts c;
  ASSERT_TRUE(seq->KnownEventCounts(CameraSide::kLeft, &c));
  EXPECT_EQ(c.total, 4u);
  EXPECT_EQ(c.positive, 2u);
  EXPECT_EQ(seq->t_begin_ns(), 1029000);
  EXPECT_EQ(seq->t_end_ns(), ((int64_t{1} << 34) + 65) * 1000);
  const std::vector<std::string> notes = seq->notes();
  std::string all;
  for (const std::string& n : notes) all += n + "\n";
  const size_t off = header.size();
  EXPECT_NE(all.find("(the first at byte " + std::to_string(off + 28) + ")"), std::string::npos) << all;
  EXPECT_NE(all.find("truncated last word: 3 byte(s) at byte " + std::to_string(off + data.size() - 3)),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("1 event(s) outside the 640 x 480 sensor"), std::string::npos) << all;
  // Events through the EventSource, in two slices.
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
  bool has = false;
  int64_t next = 0;
  ASSERT_TRUE(src->PeekNextTime(&has, &next).ok());
  EXPECT_TRUE(has);
  EXPECT_EQ(next, 1029000);
  EventStream a;
  ASSERT_TRUE(src->ReadUntil(1087000, &a).ok());
  EXPECT_EQ(a.size(), 1u);
  ASSERT_TRUE(src->PeekNextTime(&has, &next).ok());
  EXPECT_EQ(next, 1087000);
  ASSERT_TRUE(src->ReadUntil(INT64_MAX, &a).ok());
  EXPECT_TRUE(src->Done());
  ASSERT_EQ(a.size(), 4u);
  ExpectEvent(a, 3, 1, 1, (int64_t{1} << 34) + 65, 0);
  ASSERT_TRUE(src->PeekNextTime(&has, &next).ok());
  EXPECT_FALSE(has);
  EXPECT_FALSE(seq->OpenEvents(CameraSide::kRight, &src).ok());
}

// EVT3 round trip through the project's independent EVT3 encoder (the one the
// bag writer uses), across two 2^24 us rollovers, read in small chunks.
TEST(PropheseeRaw, Evt3RoundTripThroughTheBagEncoder) {
  std::mt19937 rng(7);
  EventStream ev;
  int64_t t_us = 100;
  while (t_us < 40000000) {
    const int n = 1 + static_cast<int>(rng() % 4);
    const uint16_t y = static_cast<uint16_t>(rng() % 480);
    const uint8_t p = rng() & 1;
    uint16_t x = static_cast<uint16_t>(rng() % 600);
    for (int k = 0; k < n; ++k, x = static_cast<uint16_t>(x + 1 + rng() % 3)) ev.Append(x, y, t_us * 1000, p);
    t_us += 1 + static_cast<int64_t>(rng() % 400);
  }
  std::vector<uint8_t> words;
  EncodeEvt3(ev.All(), 0, &words);
  const std::string path = WriteFile("rt.raw", "% evt 3.0\n% geometry 640x480\n% end\n", words);
  PropheseeRawHeader h;
  ASSERT_TRUE(ReadPropheseeRawHeader(path, 0, 0, &h).ok());
  std::unique_ptr<PropheseeRawReader> r;
  ASSERT_TRUE(PropheseeRawReader::Open(path, h, &r).ok());
  r->set_chunk_bytes(1001);
  EventStream got;
  for (int64_t t = 0; !r->Done(); t += 333333333) ASSERT_TRUE(r->ReadUntil(t, &got).ok());
  ASSERT_EQ(got.size(), ev.size());
  for (size_t i = 0; i < ev.size(); ++i) {
    ASSERT_EQ(got[i].t_ns, ev[i].t_ns) << i;
    ASSERT_EQ(got[i].x, ev[i].x) << i;
    ASSERT_EQ(got[i].y, ev[i].y) << i;
    ASSERT_EQ(got[i].polarity, ev[i].polarity) << i;
  }
  EXPECT_EQ(r->decoder().stats().rollovers, 2u);
}

TEST(PropheseeRaw, OutOfOrderWordsAreDeliveredSorted) {
  Bytes w;
  w.U32(0x80000010u);                   // 1024 us
  w.U32((10u << 22) | (1u << 11) | 1);  // 1034
  w.U32((20u << 22) | (2u << 11) | 1);  // 1044
  w.U32((5u << 22) | (3u << 11) | 1);   // 1029: earlier than both
  w.U32((30u << 22) | (4u << 11) | 1);  // 1054
  const std::string path = WriteFile("unsorted.raw", "% evt 2.0\n% geometry 640x480\n% end\n", w.b);
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenSequence(path, SequenceOpenOptions(), &seq).ok());
  EXPECT_EQ(seq->t_begin_ns(), 1029000);
  std::unique_ptr<EventSource> src;
  ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
  EventStream a;
  ASSERT_TRUE(src->ReadUntil(INT64_MAX, &a).ok());
  ASSERT_EQ(a.size(), 4u);
  EXPECT_TRUE(a.IsTimeSorted());
  EXPECT_EQ(a[0].x, 3);
  ASSERT_EQ(seq->notes().size(), 1u);
  EXPECT_NE(seq->notes()[0].find("1 event(s) earlier"), std::string::npos);
}

// EVT 2.0 / 2.1 (both word orders) round trips through the encoders, with a
// 2^34 us time-high rollover and vectors.
TEST(PropheseeRaw, Evt2AndEvt21RoundTrips) {
  std::mt19937 rng(3);
  EventStream ev;
  int64_t t_us = (int64_t{1} << 34) - 2000000;
  for (int i = 0; i < 20000; ++i) {
    const uint16_t y = static_cast<uint16_t>(rng() % 480);
    uint16_t x = static_cast<uint16_t>(rng() % 630);
    for (int k = 0, n = 1 + static_cast<int>(rng() % 5); k < n && x < 640;
         ++k, x = static_cast<uint16_t>(x + 1))
      ev.Append(x, y, t_us * 1000, 1);
    t_us += static_cast<int64_t>(rng() % 300);
  }
  const struct {
    const char* header;
    int kind;
  } kinds[] = {{"% evt 2.0\n% geometry 640x480\n% end\n", 0},
               {"% evt 2.1\n% geometry 640x480\n% end\n", 1},
               {"% evt 2.1\n% endianness legacy\n% geometry 640x480\n% end\n", 2}};
  for (const auto& k : kinds) {
    SCOPED_TRACE(k.header);
    std::vector<uint8_t> words;
    if (k.kind == 0)
      EncodeEvt2(ev.All(), &words);
    else
      EncodeEvt21(ev.All(), k.kind == 2, &words);
    const std::string path = WriteFile("rt2_" + std::to_string(k.kind) + ".raw", k.header, words);
    std::unique_ptr<Sequence> seq;
    ASSERT_TRUE(OpenSequence(path, SequenceOpenOptions(), &seq).ok());
    EXPECT_TRUE(seq->notes().empty());
    std::unique_ptr<EventSource> src;
    ASSERT_TRUE(seq->OpenEvents(CameraSide::kLeft, &src).ok());
    EventStream got;
    ASSERT_TRUE(src->ReadUntil(INT64_MAX, &got).ok());
    ASSERT_EQ(got.size(), ev.size());
    for (size_t i = 0; i < ev.size(); ++i) {
      ASSERT_EQ(got[i].t_ns, ev[i].t_ns) << i;
      ASSERT_EQ(got[i].x, ev[i].x) << i;
      ASSERT_EQ(got[i].y, ev[i].y) << i;
    }
  }
}

}  // namespace
}  // namespace evtrack
