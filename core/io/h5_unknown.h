#pragma once
// The last HDF5 "format": a file with the HDF5 signature that no layout
// (M3ED, TUM-VIE, MVSEC, DSEC) recognised. Opening it always fails, with the
// reason: a truncated file names the end-of-file address its superblock
// records and the bytes present; a readable file of an unknown layout lists
// its top-level objects and the datasets each known layout looks for.
#include <cstdint>
#include <string>

#include "core/status.h"

namespace evtrack {

// True if `path` starts with the HDF5 signature (at byte 0).
bool HasHdf5Signature(const std::string& path);
// The end-of-file address of the superblock (versions 0..3), or an error
// naming the file and the byte offset of what cannot be read.
Status ReadHdf5EndOfFileAddress(const std::string& path, uint64_t* eof_address);
// Registers "hdf5" (after every HDF5 layout).
void RegisterUnknownHdf5Format();

}  // namespace evtrack
