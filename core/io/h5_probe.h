// A guard against libhdf5 crashing on damaged files.
//
// libhdf5 1.10 (Debian's) crashes on some damaged metadata instead of
// returning an error: a layout message whose chunk dimension is 0 makes
// H5Dopen2 divide by zero (SIGFPE, found by fuzz_h5_events), and no HDF5 error
// handler catches that. So every file evtrack reads is first opened the way
// the readers will open it in a separate process (h5::OpenFileReadOnly calls
// ProbeFile before its own H5Fopen).
#pragma once

#include <cstdint>
#include <string>

#include "core/status.h"

namespace evtrack {
namespace h5 {

// Has a worker process open `path` (H5Fopen) and every object in it
// (following hard links group by group, each object once, 32 groups deep),
// querying each dataset's type, dataspace and creation properties as the
// readers do. Returns an error naming `path` and the object if the worker was
// killed while opening it (a crash inside libhdf5) or took more than 60 s; Ok
// if it finished, if libhdf5 could not open the file there either (the
// caller's own open reports that), or if no process could be started (then
// nothing is checked). A file that passed is remembered by device, inode, size
// and modification time and not probed again.
//
// The workers are forked by a prober process, itself forked from this one at
// the first call (and again if it is lost): it closes every inherited file
// descriptor (an HDF5 writer's lock must not outlive the parent's close),
// restarts libhdf5 (H5close, forgetting the parent's open files), resets its
// crash signals to the defaults (no sanitizer or fuzzer handler reports a
// worker's crash as this process's), sends stdout to /dev/null and dies with
// this process. A fork of the small prober per file instead of one of this
// process: forking a large process here cost 4-45 ms. Thread-safe (one probe
// at a time).
Status ProbeFile(const std::string& path);

// How many prober processes ProbeFile forked in this process (tests).
uint64_t ProbersStarted();

}  // namespace h5
}  // namespace evtrack
