#pragma once
// iniVation DV recordings (AEDAT 4.0, `.aedat4`) behind the Sequence interface.
//
// Layout: "#!AER-DAT4.0\r\n"; an int32 (LE) length and that many bytes of the
// IOHeader FlatBuffer { compression: int32 (0 none, 1 LZ4, 2 LZ4 high, 3 zstd,
// 4 zstd high), dataTablePosition: int64 (-1: none), infoNode: string (XML
// naming each stream: <node name="ID"> with typeIdentifier EVTS / IMUS / TRIG
// / FRME, originalOutputName, and an info node with sizeX / sizeY) }; then
// packets: int32 stream id, int32 size, `size` bytes compressed with the
// file's compression (an LZ4 frame or a zstd frame) which decompress to a
// size-prefixed FlatBuffer; up to dataTablePosition (the index, not needed).
// EVTS packets: EventPacket { elements: [Event] } with the struct Event
// { int64 timestamp (us), int16 x, int16 y, bool on } (16 bytes, 8-aligned).
// FlatBuffers are decoded by hand with every offset bounds-checked (no
// generated code, no flatbuffers dependency).
//
// The event streams (EVTS) are the cameras: the first is left, a second one
// right (stereo). IMU, trigger and frame streams are listed by topics()
// (type = the stream's identifier, messages = packets). Opening walks the
// packet headers once (no decompression) for the counts and the time range
// (first and last event packet decoded). Times: t_ns = timestamp * 1000 (DV
// stamps are Unix microseconds). Events must not go back in time within a
// stream; a pixel outside sizeX x sizeY is an error. Errors name the file
// and the byte offset (of the packet, or of the bad field inside the
// decompressed packet).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/io/dataset_config.h"
#include "core/io/sequence.h"

namespace evtrack {

struct Aedat4Stream {
  int id = 0;
  std::string type;           // "EVTS", "IMUS", "TRIG", "FRME", ...
  std::string name;           // originalOutputName ("events", "imu", ...)
  int width = 0, height = 0;  // EVTS / FRME: sizeX, sizeY
  uint64_t packets = 0;
  uint64_t first_packet_offset = 0, last_packet_offset = 0;
};

struct Aedat4Header {
  int compression = 0;
  int64_t data_table_position = -1;
  uint64_t packets_offset = 0;  // first packet header
  uint64_t packets_end = 0;     // dataTablePosition, or the file size
  std::string info_xml;
  std::vector<Aedat4Stream> streams;
};

// Reads the header and walks the packet headers. Errors name the file and
// offset (bad magic, truncated header, a packet size past the end, a packet
// of a stream the header does not name, an unsupported compression).
Status ReadAedat4Header(const std::string& path, Aedat4Header* out);
bool IsAedat4File(const std::string& path);

// Decodes one decompressed EVTS packet (a size-prefixed EventPacket
// FlatBuffer), appending to *out. `where` prefixes errors (file and packet
// offset); offsets in messages are inside the decompressed packet.
Status DecodeAedat4EventPacket(const uint8_t* data, size_t size, const std::string& where, EventStream* out);
// Decompresses a packet body with the file's compression.
Status DecompressAedat4(int compression, const uint8_t* data, size_t size, const std::string& where,
                        std::vector<uint8_t>* out);

// Writers (fixtures, benchmarks): a size-prefixed EventPacket FlatBuffer, and
// a file with one EVTS stream per camera (ids 0 and 1, width x height),
// `per_packet` events per packet, packets interleaved in time, compressed
// with `compression` (0 none, 1 LZ4 frame, 3 zstd).
void EncodeAedat4EventPacket(const EventView& events, std::vector<uint8_t>* out);
Status WriteAedat4Events(const std::string& path, int compression, const EventStream& left,
                         const EventStream* right, int width, int height, size_t per_packet);

Status OpenAedat4Sequence(const std::string& path, const DatasetConfig& config,
                          std::unique_ptr<Sequence>* out);
void RegisterAedat4Format();

}  // namespace evtrack
