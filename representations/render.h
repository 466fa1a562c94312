#pragma once
// Renders a representation of a sequence at one time, as PNGs (what
// `evtrack render` does, callable from tests and other tools).
//
// Reads the camera's events from the start of the sequence in chunks of
// `chunk_s` (memory bounded by one chunk plus the representation's state),
// feeds every event with t <= t_begin_ns() + t_s, and writes
//   DIR/<rep>_<T>.png           the positive image I (0..255)
//   DIR/<rep>_<T>_negative.png  the tracking image Ibar = 255 - G * I
// at the rectified resolution, where <T> = FormatRenderTime(t_s).
#include <cstdint>
#include <string>

#include "core/config.h"
#include "core/io/sequence.h"
#include "core/status.h"

namespace evtrack {

struct RenderRequest {
  std::string rep = "ts";  // representation name (RepresentationNames())
  double t_s = 0.0;        // seconds from the start of the sequence
  std::string out_dir;     // created if missing
  CameraSide side = CameraSide::kLeft;
  YamlReader* rep_options = nullptr;  // the representation's YAML keys, or null for defaults
  double chunk_s = 0.05;              // read granularity

  bool Check(std::string* why) const;
};

struct RenderResult {
  std::string positive_png, negative_png;
  int width = 0, height = 0;
  int64_t t_ns = 0;          // absolute query time
  int64_t stamp_ns = 0;      // the tracking image's stamp (EM window middle if configured)
  uint64_t events_read = 0;  // events fed to the representation
};

// <T> in file names: seconds with up to 6 decimals, trailing zeros removed
// ("0.5", "1", "0.015").
std::string FormatRenderTime(double t_s);

// Errors: bad request, t outside [0, duration], unreadable events, unknown
// representation or bad options (Error thrown by the factory is converted),
// unwritable output.
Status RenderAt(const Sequence& seq, const RenderRequest& request, RenderResult* result);

}  // namespace evtrack
