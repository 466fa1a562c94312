// One AEDAT 4.0 packet body: byte 0 % 5 is the compression (the IOHeader's
// code: 0 none, 1 / 2 LZ4, 3 / 4 zstd), the rest is decompressed with it and decoded
// as a size-prefixed EventPacket FlatBuffer. Reaches the hand-written
// FlatBuffer decoder with valid frames, which mutations of whole files rarely
// produce.
#include <vector>

#include "core/io/aedat4.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evtrack;
  if (size < 1) return 0;
  std::vector<uint8_t> body;
  if (!DecompressAedat4(data[0] % 5, data + 1, size - 1, "packet", &body).ok()) return 0;
  EventStream out;
  DecodeAedat4EventPacket(body.data(), body.size(), "packet", &out);
  return 0;
}
