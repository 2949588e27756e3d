#pragma once
// Image-based lighting on the CPU (GL-free): equirectangular environments, their prefiltered
// irradiance and GGX specular maps, and the split-sum BRDF table the `pbr` style samples.
//
// Directions are world space, +Y up; a default camera (azimuth 0) sits at +Z looking towards -Z.
// The equirectangular mapping (GLSL uses the same formulas; atan(y, x) is GLSL's two-argument
// atan, i.e. C's atan2):
//   u = atan(dir.x, -dir.z) / (2*pi) + 0.5        v = acos(clamp(dir.y, -1, 1)) / pi
//   phi = (u - 0.5) * 2*pi, theta = v * pi:
//   dir = (sin(theta) * sin(phi), cos(theta), -sin(theta) * cos(phi))
// so u = 0.5 is -Z (the image centre), u = 0.25 is -X, u = 0.75 is +X, u = 0 and 1 are +Z
// (the seam); v = 0 is +Y (top row), v = 1 is -Y (bottom row). Texel (x, y) of a w x h image has
// its centre at u = (x + 0.5) / w, v = (y + 0.5) / h; sampling wraps in u and clamps in v.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace atelier {

// Linear RGB radiance, rgb[(y * width + x) * 3 + c], rows from top (+Y) to bottom (-Y).
struct EnvironmentImage {
  int width = 0, height = 0;
  std::vector<float> rgb;
};

// The largest value kept: half floats (GL_RGB16F) hold it.
inline constexpr float kMaxRadiance = 65504.0f;

// A radiance value as the prefilter uses it: NaN, infinities and negatives become 0, values
// above kMaxRadiance become kMaxRadiance.
float sanitizeRadiance(float value);

// The unit direction of (u, v) and its inverse (formulas above). equirectUv returns u in
// [0, 1] and v in [0, 1]; `dir` need not be unit length but must not be zero.
glm::vec3 equirectDirection(float u, float v);
glm::vec2 equirectUv(glm::vec3 dir);

// A neutral photo studio (after model-viewer's "neutral"): a grey room, floor darker and
// ceiling lighter, lit by four soft-edged rounded softboxes of radiance 4-8: a large key above,
// in front (+Z) and to the left (-X), a fill to the right, a rim behind and one overhead.
// Deterministic (pure arithmetic). Throws Error(kInvalidArgument) for a non-positive size.
EnvironmentImage makeStudioEnvironment(int width = 256, int height = 128);

// Every texel `radiance` (for white-furnace tests). Throws Error(kInvalidArgument) for a
// non-positive size.
EnvironmentImage makeUniformEnvironment(glm::vec3 radiance, int width = 64, int height = 32);

struct PrefilteredEnvironment {
  // (1/pi) * integral of L(l) * max(0, n.l) over the sphere, per texel direction n: a uniform
  // environment of radiance L gives L, so the shader's diffuse is albedo * irradiance(n).
  EnvironmentImage irradiance;
  // Level i: the source prefiltered by GGX for roughness r = i / (levels - 1) (alpha = r * r),
  // split-sum with N = V = R. Level 0 is the source resampled; each level is half the size of
  // the one before it, never smaller than 8 x 4 (so the last levels may share a size).
  std::vector<EnvironmentImage> specular;
};

// Prefilters an environment for image-based lighting. The irradiance map (irradianceWidth x
// irradianceWidth/2) is evaluated from order-2 spherical harmonics (9 coefficients, texels
// weighted by their solid angle). Specular level 0 is specularWidth x specularWidth/2; the
// others importance-sample GGX (Hammersley) and read a box-filtered mip of the source chosen
// from each sample's pdf (filtered importance sampling), which keeps small bright lights from
// becoming fireflies. Source values go through sanitizeRadiance. Single-threaded, deterministic;
// ~60 ms for a 256 x 128 source with the defaults (-O2, one core), ~90 ms for 1024 x 512.
// Throws Error(kInvalidArgument) for an empty source, rgb.size() != width * height * 3, widths
// below 2 or levels below 1.
PrefilteredEnvironment prefilterEnvironment(const EnvironmentImage& source, int specularWidth = 128,
                                            int levels = 6, int irradianceWidth = 32);

// The split-sum BRDF table: (A, B) with specular = prefiltered * (F0 * A + B), indexed
// [y * size + x], x for N.V = (x + 0.5) / size, y for roughness = (y + 0.5) / size
// (alpha = roughness^2). GGX importance sampling, Schlick Fresnel, height-correlated Smith-GGX
// visibility (not the separable Schlick-GGX with k = alpha/2). Throws Error(kInvalidArgument)
// for a size below 1.
std::vector<glm::vec2> makeBrdfLut(int size = 64);

// `image` resampled bilinearly to width x height (wrapping in u, clamped in v), e.g. every
// specular level to level 0's size for one GL array texture. A copy when the size is the same.
EnvironmentImage resampleEnvironment(const EnvironmentImage& image, int width, int height);

// FNV-1a 64 over the width, height and float bytes: a cache key for prefiltered maps.
std::uint64_t environmentKey(const EnvironmentImage& image);

}  // namespace atelier
