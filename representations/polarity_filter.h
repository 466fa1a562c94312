#pragma once
// Which events a representation uses, by polarity (YAML key `polarity`):
// "both" (default, polarity ignored, as the reference), "on" (only ON,
// polarity 1), "off" (only OFF, polarity 0).
#include <cstdint>
#include <string>

namespace evtrack {

enum class PolarityMode { kBoth, kOn, kOff };

bool ParsePolarityMode(const std::string& name, PolarityMode* mode);
const char* PolarityModeName(PolarityMode mode);

inline bool PolarityAccepted(PolarityMode mode, uint8_t polarity) {
  return mode == PolarityMode::kBoth || (mode == PolarityMode::kOn) == (polarity != 0);
}

}  // namespace evtrack
