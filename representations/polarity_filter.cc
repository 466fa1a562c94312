#include "representations/polarity_filter.h"

namespace evtrack {

bool ParsePolarityMode(const std::string& name, PolarityMode* mode) {
  if (name == "both")
    *mode = PolarityMode::kBoth;
  else if (name == "on")
    *mode = PolarityMode::kOn;
  else if (name == "off")
    *mode = PolarityMode::kOff;
  else
    return false;
  return true;
}

const char* PolarityModeName(PolarityMode mode) {
  switch (mode) {
    case PolarityMode::kBoth:
      return "both";
    case PolarityMode::kOn:
      return "on";
    case PolarityMode::kOff:
      return "off";
  }
  return "?";
}

}  // namespace evtrack
