// The project's sequence folder: sequence.yaml = the input (calib.yaml and
// the events are absent, so opening stops after sequence.yaml at the latest).
#include "core/io/evtrack_format.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evtrack;
  fuzz::WriteFile("seq/sequence.yaml", data, size);
  std::unique_ptr<Sequence> seq;
  OpenSequenceFolder(fuzz::ScratchDir() + "/seq", &seq);
  return 0;
}
