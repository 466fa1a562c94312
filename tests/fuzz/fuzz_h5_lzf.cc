// evtrack's HDF5 LZF filter (M3ED's compression) on one chunk: bytes 0-1 give
// the chunk size the dataset declares (cd_values[2]; 0 = unknown, the filter
// grows its output), the rest is the compressed chunk.
#include "core/io/h5_filters.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evtrack;
  if (size < 2) return 0;
  const unsigned chunk_bytes = static_cast<unsigned>(data[0]) | static_cast<unsigned>(data[1]) << 8;
  std::string out;
  LzfFilterForTest(true, data + 2, size - 2, chunk_bytes, &out);
  return 0;
}
