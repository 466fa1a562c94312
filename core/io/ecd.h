#pragma once
// Event Camera Dataset (Mueggler et al., rpg.ifi.uzh.ch/davis_data.html)
// text folders behind the Sequence interface:
//   events.txt       one event per line "t x y p": t in seconds (decimal,
//                    parsed exactly to ns), x column, y row, p in {0, 1}
//   calib.txt        "fx fy cx cy k1 k2 p1 p2 k3" (radtan, 5 coefficients)
//   groundtruth.txt  "t px py pz qx qy qz qw" (T_world_cam), optional
// Monocular (DAVIS240C, 240 x 180 unless the dataset config's sensor size
// says otherwise): has_right() is false and OpenEvents(kRight) fails saying
// so. Events are streamed from the file in 1 MB blocks; every error names the
// file and the 1-based line.
#include <memory>
#include <string>

#include "core/camera.h"
#include "core/io/dataset_config.h"
#include "core/io/sequence.h"

namespace evtrack {

// A folder holding events.txt.
bool IsEcdFolder(const std::string& path);
Status ReadEcdCalib(const std::string& path, int width, int height, PinholeCamera* cam);
// Streams events.txt (time-sorted; a decreasing stamp is an error).
Status OpenEcdEventSource(const std::string& events_txt, int width, int height,
                          std::unique_ptr<EventSource>* out);
Status OpenEcdSequence(const std::string& dir, const DatasetConfig& config, std::unique_ptr<Sequence>* out);
void RegisterEcdFormat();

// Parses a decimal number of seconds in [b, e) exactly (as ParseSecToNs,
// without allocating). False if it is not a number.
bool ParseSecToNsFast(const char* b, const char* e, int64_t* t_ns);

}  // namespace evtrack
