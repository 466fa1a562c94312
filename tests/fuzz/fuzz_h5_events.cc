// HDF5 events in the DSEC layout (H5EventReader + the pixel check), as a
// file: the bytes go through libhdf5 and then the reader's own checks.
#include "core/io/h5_events.h"
#include "tests/fuzz/fuzz_h5.h"
#include "tests/fuzz/fuzz_util.h"

namespace {
void Run(const uint8_t* data, size_t size) {
  using namespace evtrack;
  const std::string path = fuzz::WriteFile("events.h5", data, size);
  std::unique_ptr<H5EventReader> r;
  if (!H5EventReader::Open(path, &r).ok()) return;
  if (r->size() > 0) r->Seek((r->t_begin_ns() / 2 + r->t_end_ns() / 2));
  EventCounts c;
  r->CountPolarities(&c);
  r->Seek(r->t_begin_ns());
  const int64_t t0 = r->t_begin_ns();
  std::unique_ptr<EventSource> src = CheckPixels(std::move(r), 640, 480);
  fuzz::DrainEvents(src.get(), t0);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Run(data, size);
  evtrack::fuzz::CheckHdf5AllClosed();
  return 0;
}
