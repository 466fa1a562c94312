#pragma once
// TUM trajectory files: "t tx ty tz qx qy qz qw" per line, '#' comments,
// seconds written with exactly 9 decimals (epoch stamps keep nanoseconds).
#include <cstdint>
#include <string>

#include "core/status.h"
#include "core/trajectory.h"

namespace evtrack {

// Reads a TUM file. Errors name the file and the 1-based line. Quaternions are
// normalised (a zero or non-finite one is an error). Stamps must increase
// unless allow_unsorted (then the trajectory is sorted). ns_per_stamp_unit:
// the unit of the first column (kNsPerSec: seconds; 1000: microseconds, as
// TUM-VIE's mocap_data.txt), parsed exactly (decimals kept to the ns).
Status ReadTum(const std::string& path, Trajectory* traj, bool allow_unsorted = false,
               int64_t ns_per_stamp_unit = 1000000000LL);
Status WriteTum(const std::string& path, const Trajectory& traj, const std::string& header_comment = "");
// True if the first non-comment line has 8 numeric columns.
bool LooksLikeTum(const std::string& path);

}  // namespace evtrack
