#pragma once
// TUM trajectory files: "t tx ty tz qx qy qz qw" per line, '#' comments,
// seconds written with exactly 9 decimals (epoch stamps keep nanoseconds).
#include <string>

#include "core/status.h"
#include "core/trajectory.h"

namespace evtrack {

// Reads a TUM file. Errors name the file and the 1-based line. Quaternions are
// normalised (a zero or non-finite one is an error). Stamps must increase
// unless allow_unsorted (then the trajectory is sorted).
Status ReadTum(const std::string& path, Trajectory* traj, bool allow_unsorted = false);
Status WriteTum(const std::string& path, const Trajectory& traj, const std::string& header_comment = "");
// True if the first non-comment line has 8 numeric columns.
bool LooksLikeTum(const std::string& path);

}  // namespace evtrack
