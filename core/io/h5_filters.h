#pragma once
// HDF5 compression filters of the event datasets, and a clear error when one
// is missing.
//
//  * 32000 LZF (h5py's filter; M3ED): registered by evtrack itself on top of
//    liblzf (Debian liblzf-dev), the same stream and parameters as h5py's
//    lzf_filter.c: cd_values[2] = the chunk size in bytes (0: grow the output
//    until it fits), a chunk that does not shrink is stored uncompressed (the
//    filter is optional).
//  * 32001 Blosc (DSEC): Debian's plugin (hdf5-filter-plugin-blosc-serial),
//    found by EnsureBloscPlugin (core/io/dsec.h).
// CheckDatasetFilters names, for a filter HDF5 cannot load, its id, its name
// and the Debian package that provides it.
#include <cstdint>
#include <string>

#include "core/io/h5_events.h"
#include "core/status.h"

namespace evtrack {

constexpr unsigned kH5FilterLzf = 32000;

// Registers the LZF filter with HDF5 (idempotent; true once available).
bool RegisterLzfFilter();
// LZF + the Blosc plugin folder: everything evtrack can provide.
void EnsureEventFilters();

// The Debian package (or "" if unknown) that provides HDF5 filter `id`.
std::string H5FilterPackage(unsigned id);

// Error "<file>: dataset '<name>' is compressed with HDF5 filter <id> (<name>),
// which is not available: install Debian's <package> ..." for the first
// filter of the dataset's pipeline HDF5 cannot load; Ok if all load.
Status CheckDatasetFilters(h5::Id dataset, const std::string& file, const std::string& name);

// Runs the registered LZF filter function on one buffer (for tests):
// decompress (H5Z_FLAG_REVERSE) or compress, with cd_values {4, 0,
// chunk_bytes}; *out = the filter's output. Error if the filter fails.
Status LzfFilterForTest(bool decompress, const uint8_t* in, size_t size, unsigned chunk_bytes,
                        std::string* out);

}  // namespace evtrack
