#pragma once
// A prefiltered environment and the split-sum BRDF table as GL textures of one context (the
// pbr style's image-based lighting). The CPU prefiltering is shared by every context of the
// process (prefilteredFor); each context uploads its own textures.
#include <cstdint>
#include <memory>

#include "atelier/core/environment.hpp"
#include "gl_resources.hpp"

namespace atelier {

struct EnvironmentTextures {
  gl::Texture irradiance;  // RGB16F equirectangular, linear filtering, repeat in u
  gl::Texture specular;    // RGB16F 3D: slice i = roughness i / (layers - 1), linear across slices
  int layers = 0;
};

// The prefiltered maps of `source` (keyed by environmentKey), computed once per process and
// kept for the last few environments: prefiltering costs tens of milliseconds.
std::shared_ptr<const PrefilteredEnvironment> prefilteredFor(const EnvironmentImage& source,
                                                             std::uint64_t key);

// Uploads prefiltered maps; every specular level is resampled to level 0's size so that one
// 3D texture holds them all. Leaves texture unit bindings changed on the active unit.
EnvironmentTextures uploadEnvironment(const PrefilteredEnvironment& maps);

// The BRDF table (kBrdfLutSize square) as an RG16F texture (clamped, linear). Same binding
// caveat.
inline constexpr int kBrdfLutSize = 64;
gl::Texture uploadBrdfLut();

}  // namespace atelier
