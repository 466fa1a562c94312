#pragma once
// ESVO's mapper denoising (esvo_Mapping's Denoising, against the flicker of
// the rpg bags' motion capture): the events are drawn as a binary image of
// their RAW pixels, the image is 3x3-median filtered (borders replicated, as
// cv::medianBlur), and an event survives when its pixel is set in the result,
// i.e. when at least 5 of the 9 pixels around it (itself included) fired.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace evtrack {

// keep[k] = whether event (x[idx[k]], y[idx[k]]) survives; events outside
// width x height do not. Deterministic, O(events).
std::vector<uint8_t> DenoiseEvents(const uint16_t* x, const uint16_t* y, const std::vector<size_t>& idx,
                                   int width, int height);

}  // namespace evtrack
