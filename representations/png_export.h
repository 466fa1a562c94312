#pragma once
// PNG export of float images (row-major, x = column): values are rounded to
// the nearest integer and clamped to 0..255, written as 8-bit grey.
#include <string>
#include <vector>

#include "core/status.h"

namespace evtrack {

// Errors name the path (cannot write / bad size).
Status WritePng(const std::string& path, int width, int height, const std::vector<float>& values);

}  // namespace evtrack
