// Prophesee RAW (% header + EVT 2.0 / 2.1 / 3.0 words), as a `.raw` file:
// header, the opening scan, then every event like `evtrack info`.
#include "core/io/dataset_config.h"
#include "core/io/prophesee_raw.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evtrack;
  const std::string path = fuzz::WriteFile("in.raw", data, size);
  std::unique_ptr<Sequence> seq;
  if (!OpenPropheseeRawSequence(path, DatasetConfig(), &seq).ok()) return 0;
  seq->notes();
  std::unique_ptr<EventSource> src;
  if (seq->OpenEvents(CameraSide::kLeft, &src).ok()) fuzz::DrainEvents(src.get(), seq->t_begin_ns());
  return 0;
}
