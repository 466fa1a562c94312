// HDF5 ground-truth depth (H5DepthReader), as a file.
#include "core/io/h5_depth.h"
#include "tests/fuzz/fuzz_h5.h"
#include "tests/fuzz/fuzz_util.h"

namespace {
void Run(const uint8_t* data, size_t size) {
  using namespace evtrack;
  const std::string path = fuzz::WriteFile("depth.h5", data, size);
  std::unique_ptr<H5DepthReader> r;
  if (!H5DepthReader::Open(path, &r).ok()) return;
  std::vector<float> frame;
  for (size_t i = 0; i < r->size() && i < 4; ++i)
    if (!r->Read(i, &frame).ok()) break;
  if (r->size() > 0) r->Nearest(0);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Run(data, size);
  evtrack::fuzz::CheckHdf5AllClosed();
  return 0;
}
