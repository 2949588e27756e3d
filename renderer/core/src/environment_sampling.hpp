#pragma once
// Reading equirectangular images (private to the core): a box-filtered mip chain, bilinear and
// trilinear lookups by direction, and the irradiance projection.
#include <vector>

#include "atelier/core/environment.hpp"

namespace atelier::envmap {

// The image with every value through sanitizeRadiance. Throws Error(kInvalidArgument) for an
// empty image or one whose rgb size is not width * height * 3.
EnvironmentImage sanitizedCopy(const EnvironmentImage& source);

// `base` and its 2x2 box halvings, down to the first level 4 texels wide or 2 high.
std::vector<EnvironmentImage> mipChain(EnvironmentImage base);

// Bilinear at (u, v): wraps in u, clamps in v (texel centres at (x + 0.5) / width).
glm::vec3 sampleBilinear(const EnvironmentImage& image, glm::vec2 uv);

// Bilinear in the two mips either side of `lod` (clamped to the chain), blended.
glm::vec3 sampleTrilinear(const std::vector<EnvironmentImage>& mips, glm::vec3 dir, float lod);

// The (1/pi)-normalised cosine convolution of `source`, width x width/2, from order-2
// spherical harmonics.
EnvironmentImage irradianceMap(const EnvironmentImage& source, int width);

}  // namespace atelier::envmap
