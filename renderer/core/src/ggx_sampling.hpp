#pragma once
// GGX importance sampling shared by the specular prefilter and the BRDF table (private).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

namespace atelier::ggx {

inline constexpr float kPi = 3.14159265358979f;

// Point i of n of the Hammersley set: (i / n, radical inverse of i in base 2). Low discrepancy
// and deterministic, so every run gives the same maps.
inline glm::vec2 hammersley(std::uint32_t i, std::uint32_t n) {
  std::uint32_t bits = i;
  bits = (bits << 16u) | (bits >> 16u);
  bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
  bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
  bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
  bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
  return {(static_cast<float>(i) + 0.5f) / static_cast<float>(n),
          static_cast<float>(bits) * 2.3283064365386963e-10f};
}

// A half vector distributed as D(h) * (n.h) around n = +Z (tangent space).
inline glm::vec3 sampleHalfVector(glm::vec2 xi, float alpha) {
  const float phi = 2.0f * kPi * xi.y;
  const float cosTheta = std::sqrt((1.0f - xi.x) / (1.0f + (alpha * alpha - 1.0f) * xi.x));
  const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
  return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

// The GGX (Trowbridge-Reitz) normal distribution D at n.h.
inline float distribution(float nDotH, float alpha) {
  const float a2 = alpha * alpha;
  const float d = nDotH * nDotH * (a2 - 1.0f) + 1.0f;
  return a2 / (kPi * d * d);
}

}  // namespace atelier::ggx
