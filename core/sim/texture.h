#pragma once
// Textures for the simulator: a float intensity image in [0, 1] with a
// precomputed mip pyramid (2x2 box filter per level), sampled trilinearly so
// that sub-pixel motion gives smooth intensity changes instead of aliasing.
//
// Texture coordinates (u, v) are in level-0 texels, texel (i, j) covering
// [i, i+1) x [j, j+1) (centre at i + 0.5); addressing clamps to the edge.
// Procedural generators are deterministic functions of their seed.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/random.h"

namespace evtrack {
namespace sim {

class MipTexture {
 public:
  MipTexture() = default;
  // Takes a width x height row-major image (values in [0, 1]) and builds the pyramid.
  MipTexture(int width, int height, std::vector<float> level0);

  int width() const { return levels_.empty() ? 0 : levels_[0].w; }
  int height() const { return levels_.empty() ? 0 : levels_[0].h; }
  int num_levels() const { return static_cast<int>(levels_.size()); }
  // lod = log2(texels per screen pixel) (<= 0: level 0, bilinear).
  inline float Sample(float u, float v, float lod) const;
  // Bilinear sample of one level (u, v in level-0 texels).
  inline float SampleLevel(float u, float v, int level) const;
  float Texel(int level, int x, int y) const { return levels_[level].data[size_t(y) * levels_[level].w + x]; }

 private:
  struct Level {
    int w = 0, h = 0;
    std::vector<float> data;
    float scale = 1;  // level texels per level-0 texel
  };
  std::vector<Level> levels_;
};

inline float MipTexture::SampleLevel(float u, float v, int level) const {
  const Level& L = levels_[level];
  const float scale = L.scale;
  // Clamp to the edge first so that the integer conversion below is a floor.
  const float x = std::min(std::max(u * scale - 0.5f, 0.0f), static_cast<float>(L.w - 1));
  const float y = std::min(std::max(v * scale - 0.5f, 0.0f), static_cast<float>(L.h - 1));
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = x - static_cast<float>(x0), ay = y - static_cast<float>(y0);
  const int x1 = x0 + 1 < L.w ? x0 + 1 : x0;
  const float* r0 = &L.data[size_t(y0) * L.w];
  const float* r1 = y0 + 1 < L.h ? r0 + L.w : r0;
  const float a = r0[x0] + ax * (r0[x1] - r0[x0]);
  const float b = r1[x0] + ax * (r1[x1] - r1[x0]);
  return a + ay * (b - a);
}

inline float MipTexture::Sample(float u, float v, float lod) const {
  if (!(lod > 0.0f)) return SampleLevel(u, v, 0);
  const int last = num_levels() - 1;
  const int l0 = std::min(static_cast<int>(lod), last);
  if (l0 >= last) return SampleLevel(u, v, last);
  const float a = lod - static_cast<float>(l0);
  const float s0 = SampleLevel(u, v, l0);
  const float s1 = SampleLevel(u, v, l0 + 1);
  return s0 + a * (s1 - s0);
}

// "office": mid-grey wall with many high-contrast rectangles, frames and
// lines at scales from ~2 cm to ~50 cm (size given in metres x texels/m).
MipTexture MakeOfficeTexture(uint64_t seed, int width, int height, double texels_per_m);
// "poster": natural-image-like multi-scale texture (1/f value noise with a
// contrast curve, plus blobs with sharp boundaries).
MipTexture MakePosterTexture(uint64_t seed, int width, int height, double texels_per_m);
// "checkerboard": squares of ~15 cm (seed jitters size and phase), 0.1 / 0.9.
MipTexture MakeCheckerTexture(uint64_t seed, int width, int height, double texels_per_m);

}  // namespace sim
}  // namespace evtrack
