#pragma once
// The HDF5 harnesses' extra check: once a reader is destroyed, no HDF5
// object it opened may still be open. A leaked id keeps the file open inside
// libhdf5, so the next open of the same path would see that file's stale
// metadata instead of the new bytes (and libhdf5 leaks what it cached).
#include <hdf5.h>

#include <cstdio>
#include <cstdlib>

namespace evtrack {
namespace fuzz {

inline void CheckHdf5AllClosed() {
  const ssize_t open = H5Fget_obj_count(static_cast<hid_t>(H5F_OBJ_ALL), H5F_OBJ_ALL);
  if (open != 0) {
    std::fprintf(stderr, "fuzz: %zd HDF5 object(s) still open after the reader was destroyed\n", open);
    std::abort();
  }
}

}  // namespace fuzz
}  // namespace evtrack
