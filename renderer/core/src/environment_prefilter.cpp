// The prefilter's entry point and the GGX specular levels (Karis 2013, split sum, N = V = R).
#include <algorithm>
#include <cmath>
#include <string>

#include "atelier/core/environment.hpp"
#include "atelier/core/error.hpp"
#include "environment_sampling.hpp"
#include "ggx_sampling.hpp"

namespace atelier {

namespace {

// Samples per texel of the rough levels: with filtered importance sampling 256 are smooth (the
// lobe is covered by a few wide mip reads, not many sharp ones).
constexpr int kSamples = 256;

// One GGX sample of the lobe around +Z in tangent space, with N = V: its light direction, its
// weight (N.L) and the source mip whose texels match its share of the lobe's solid angle.
struct LobeSample {
  glm::vec3 light;
  float weight, lod;
};

std::vector<LobeSample> lobe(float alpha, float texelSolidAngle, float minLod) {
  std::vector<LobeSample> samples;
  for (int i = 0; i < kSamples; ++i) {
    const glm::vec3 h = ggx::sampleHalfVector(ggx::hammersley(i, kSamples), alpha);
    const float nDotL = 2.0f * h.z * h.z - 1.0f;
    if (nDotL <= 0.0f) continue;
    // With N = V, pdf(l) = D(h) (n.h) / (4 v.h) = D(h) / 4.
    const float pdf = std::max(ggx::distribution(h.z, alpha) * 0.25f, 1e-8f);
    const float sampleSolidAngle = 1.0f / (kSamples * pdf);
    // Colbert & Krivanek's +1: a slightly wider read hides the sample pattern.
    const float lod = 0.5f * std::log2(sampleSolidAngle / texelSolidAngle) + 1.0f;
    samples.push_back({{2.0f * h.z * h.x, 2.0f * h.z * h.y, nDotL}, nDotL, std::max(lod, minLod)});
  }
  return samples;
}

// The mip level whose texels are as wide as those of an output `width` texels wide: reading no
// finer keeps an output texel from missing a small light that falls between texel centres.
float footprintLod(const std::vector<EnvironmentImage>& mips, int width) {
  return std::max(0.0f, std::log2(static_cast<float>(mips[0].width) / width));
}

EnvironmentImage specularLevel(const std::vector<EnvironmentImage>& mips, int width,
                               float roughness) {
  EnvironmentImage out{width, std::max(1, width / 2), {}};
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  const float minLod = footprintLod(mips, width);
  std::vector<LobeSample> samples;
  if (roughness > 0.0f) {
    const float texelSolidAngle =
        4.0f * ggx::kPi / (static_cast<float>(mips[0].width) * mips[0].height);
    samples = lobe(roughness * roughness, texelSolidAngle, minLod);
  }
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const glm::vec3 n = equirectDirection((x + 0.5f) / out.width, (y + 0.5f) / out.height);
      glm::vec3 sum(0.0f);
      if (samples.empty()) {
        sum = envmap::sampleTrilinear(mips, n, minLod);
      } else {
        // Any frame around n will do: the lobe is symmetric about it.
        const glm::vec3 up =
            std::abs(n.z) < 0.999f ? glm::vec3(0.0f, 0.0f, 1.0f) : glm::vec3(1.0f, 0.0f, 0.0f);
        const glm::vec3 t = glm::normalize(glm::cross(up, n)), b = glm::cross(n, t);
        float weight = 0.0f;
        for (const LobeSample& s : samples) {
          const glm::vec3 l = t * s.light.x + b * s.light.y + n * s.light.z;
          sum += envmap::sampleTrilinear(mips, l, s.lod) * s.weight;
          weight += s.weight;
        }
        sum /= weight;
      }
      // Rounding in the weighted mean can step past kMaxRadiance, which a half float would
      // turn into infinity.
      float* o = &out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3];
      for (int c = 0; c < 3; ++c) o[c] = sanitizeRadiance(sum[c]);
    }
  return out;
}

}  // namespace

PrefilteredEnvironment prefilterEnvironment(const EnvironmentImage& source, int specularWidth,
                                            int levels, int irradianceWidth) {
  if (specularWidth < 2 || irradianceWidth < 2 || levels < 1)
    throw Error(ErrorCode::kInvalidArgument,
                "prefilter sizes must be at least 2 texels wide and 1 level, not specular " +
                    std::to_string(specularWidth) + ", irradiance " +
                    std::to_string(irradianceWidth) + ", levels " + std::to_string(levels));
  const std::vector<EnvironmentImage> mips = envmap::mipChain(envmap::sanitizedCopy(source));
  PrefilteredEnvironment out;
  out.irradiance = envmap::irradianceMap(mips[0], irradianceWidth);
  const int minWidth = std::min(specularWidth, 8);
  for (int level = 0; level < levels; ++level) {
    const float roughness = levels > 1 ? static_cast<float>(level) / (levels - 1) : 0.0f;
    const int width = std::max(specularWidth >> std::min(level, 30), minWidth);
    out.specular.push_back(specularLevel(mips, width, roughness));
  }
  return out;
}

}  // namespace atelier
