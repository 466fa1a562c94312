// Event Camera Dataset folder: events.txt = the input, read like `evtrack
// info` does (open: first and last line; then every event in chunks).
#include "core/io/dataset_config.h"
#include "core/io/ecd.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evtrack;
  fuzz::WriteFile("ecd/events.txt", data, size);
  std::unique_ptr<Sequence> seq;
  if (!OpenEcdSequence(fuzz::ScratchDir() + "/ecd", DatasetConfig(), &seq).ok()) return 0;
  std::unique_ptr<EventSource> src;
  if (seq->OpenEvents(CameraSide::kLeft, &src).ok()) fuzz::DrainEvents(src.get(), seq->t_begin_ns());
  return 0;
}
