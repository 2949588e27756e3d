#pragma once
// The sRGB transfer curve on the CPU (GL-free), exact as shaders/material.glsl's.
#include <glm/glm.hpp>

namespace atelier {

// A colour parameter (sRGB, components clamped to [0, 1]) as the linear value shaders light
// with.
glm::vec3 srgbToLinear(glm::vec3 srgb);

}  // namespace atelier
