#pragma once
// GPU copies of the procedural textures for one seed.
#include <cstdint>

#include "gl_resources.hpp"

namespace atelier {

struct ProceduralSet {
  gl::Texture paper;      // R8 512x512, tileable paper height
  gl::Texture noiseLow;   // R8 512x512, low-frequency turbulence
  gl::Texture noiseHigh;  // R8 512x512, high-frequency dispersion
  gl::Texture hatching;   // R8 2D array 256x256 x 6 levels, nested tonal art map
  int hatchingLevels = 0;
};

// Generates (CPU, deterministic per seed) and uploads the set. Mipmapped, repeat-wrapped.
ProceduralSet makeProceduralSet(std::uint64_t seed);

}  // namespace atelier
