#pragma once
// GPU copies of the procedural textures for one seed.
#include <cstdint>

#include "gl_resources.hpp"

namespace atelier {

struct ProceduralSet {
  gl::Texture paper;      // R8 512x512, tileable paper height
  gl::Texture noiseLow;   // R8 512x512, low-frequency turbulence
  gl::Texture noiseHigh;  // R8 512x512, high-frequency dispersion
  gl::Texture hatchA;     // RGBA8 256x256: tonal art map levels 0-3 (one per channel)
  gl::Texture hatchB;     // RGBA8 256x256: levels 4-5 in r, g
};

// Generates (CPU, deterministic per seed) and uploads the set. Mipmapped, repeat-wrapped.
ProceduralSet makeProceduralSet(std::uint64_t seed);

}  // namespace atelier
