#include "atelier/core/srgb.hpp"

#include <algorithm>
#include <cmath>

namespace atelier {

glm::vec3 srgbToLinear(glm::vec3 srgb) {
  // Exact, as shaders/material.glsl's decodeSrgb and encodeSrgb.
  const auto decode = [](float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
  };
  return {decode(srgb.r), decode(srgb.g), decode(srgb.b)};
}

}  // namespace atelier
