// iniVation AEDAT 4.0 (`.aedat4`), as a file: the header and packet walk of
// opening, the topics, then every event of each camera like `evtrack info`
// (decompression with the file's LZ4 / zstd, the EventPacket FlatBuffers).
#include "core/io/aedat4.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evtrack;
  const std::string path = fuzz::WriteFile("in.aedat4", data, size);
  std::unique_ptr<Sequence> seq;
  if (!OpenAedat4Sequence(path, DatasetConfig(), &seq).ok()) return 0;
  seq->topics();
  for (int s = 0; s < (seq->has_right() ? 2 : 1); ++s) {
    EventCounts c;
    seq->KnownEventCounts(static_cast<CameraSide>(s), &c);
    std::unique_ptr<EventSource> src;
    if (seq->OpenEvents(static_cast<CameraSide>(s), &src).ok())
      fuzz::DrainEvents(src.get(), seq->t_begin_ns());
  }
  return 0;
}
