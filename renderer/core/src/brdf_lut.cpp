// The split-sum BRDF table (Karis 2013): the GGX specular lobe's response to white light,
// split into a scale A and a bias B of F0 by Schlick's Fresnel.
#include <algorithm>
#include <cmath>
#include <string>

#include "atelier/core/environment.hpp"
#include "atelier/core/error.hpp"
#include "ggx_sampling.hpp"

namespace atelier {

namespace {

constexpr int kSamples = 256;

// Smith's Lambda for GGX at cos(theta) = mu > 0.
float lambda(float mu, float alpha) {
  return 0.5f * (std::sqrt(mu * mu + alpha * alpha * (1.0f - mu * mu)) / mu - 1.0f);
}

// A normal of GGX's distribution of visible normals seen from v (Heitz 2018): its pdf for l
// is G1(v) D / (4 n.v), so each sample's weight f (n.l) / pdf is G2 / G1(v) * F, never above
// F: A + B cannot exceed 1, and grazing views need no more samples than others.
glm::vec3 sampleVisibleNormal(glm::vec3 v, glm::vec2 xi, float alpha) {
  const glm::vec3 vh = glm::normalize(glm::vec3(alpha * v.x, alpha * v.y, v.z));
  const float lengthSq = vh.x * vh.x + vh.y * vh.y;
  const glm::vec3 t1 = lengthSq > 0.0f ? glm::vec3(-vh.y, vh.x, 0.0f) / std::sqrt(lengthSq)
                                       : glm::vec3(1.0f, 0.0f, 0.0f);
  const glm::vec3 t2 = glm::cross(vh, t1);
  const float r = std::sqrt(xi.x), phi = 2.0f * ggx::kPi * xi.y;
  const float p1 = r * std::cos(phi), s = 0.5f * (1.0f + vh.z);
  const float p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * r * std::sin(phi);
  const glm::vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
  return glm::normalize(glm::vec3(alpha * nh.x, alpha * nh.y, std::max(0.0f, nh.z)));
}

glm::vec2 integrate(float nDotV, float roughness) {
  const float alpha = roughness * roughness;
  const glm::vec3 v(std::sqrt(1.0f - nDotV * nDotV), 0.0f, nDotV);
  const float lambdaV = lambda(nDotV, alpha);
  glm::vec2 sum(0.0f);
  for (int i = 0; i < kSamples; ++i) {
    const glm::vec3 h = sampleVisibleNormal(v, ggx::hammersley(i, kSamples), alpha);
    const float vDotH = glm::dot(v, h);
    const glm::vec3 l = 2.0f * vDotH * h - v;
    if (l.z <= 0.0f || vDotH <= 0.0f) continue;  // below the horizon: no light
    // Height-correlated G2 / G1(v) = (1 + Lambda(v)) / (1 + Lambda(v) + Lambda(l)).
    const float weight = (1.0f + lambdaV) / (1.0f + lambdaV + lambda(l.z, alpha));
    const float c = 1.0f - vDotH, fresnel = c * c * c * c * c;
    sum += glm::vec2(1.0f - fresnel, fresnel) * weight;
  }
  return sum / static_cast<float>(kSamples);
}

}  // namespace

std::vector<glm::vec2> makeBrdfLut(int size) {
  if (size < 1)
    throw Error(ErrorCode::kInvalidArgument,
                "BRDF table size must be at least 1, not " + std::to_string(size));
  std::vector<glm::vec2> table(static_cast<std::size_t>(size) * size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      table[static_cast<std::size_t>(y) * size + x] =
          integrate((x + 0.5f) / size, (y + 0.5f) / size);
  return table;
}

}  // namespace atelier
