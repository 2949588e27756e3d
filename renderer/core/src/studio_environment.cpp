// The procedural studio: a grey room and four softboxes, evaluated per texel direction.
#include <algorithm>
#include <cmath>
#include <string>

#include "atelier/core/environment.hpp"
#include "atelier/core/error.hpp"

namespace atelier {

namespace {

// A rounded rectangle on the plane tangent to the unit sphere at `centre`, sized in that
// plane's units (0.5 is atan(0.5) = 27 degrees from the centre), with an edge `soft` wide on
// either side of its outline.
struct Softbox {
  glm::vec3 centre;
  glm::vec2 halfSize;
  float corner, soft, radiance;
};

const Softbox kBoxes[] = {
    {glm::normalize(glm::vec3(-0.6f, 0.65f, 0.75f)), {0.55f, 0.38f}, 0.12f, 0.08f, 8.0f},  // key
    {glm::normalize(glm::vec3(1.0f, 0.15f, 0.35f)), {0.18f, 0.5f}, 0.08f, 0.06f, 4.0f},    // fill
    {glm::normalize(glm::vec3(0.3f, 0.45f, -1.0f)), {0.35f, 0.25f}, 0.1f, 0.06f, 6.0f},    // rim
    {glm::normalize(glm::vec3(0.0f, 1.0f, 0.15f)), {0.45f, 0.45f}, 0.15f, 0.1f, 4.0f},     // top
};

float smoothstep(float edge0, float edge1, float x) {
  const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// Walls 0.42 at the horizon, brightening to a 0.52 ceiling and falling to a 0.27 floor (the
// floor is reached quickly below the horizon: a room, not a sky).
float room(float y) {
  if (y >= 0.0f) return 0.42f + (0.52f - 0.42f) * smoothstep(0.15f, 1.0f, y);
  return 0.42f + (0.27f - 0.42f) * smoothstep(0.0f, 0.5f, -y);
}

float softbox(const Softbox& box, glm::vec3 dir) {
  const float facing = glm::dot(dir, box.centre);
  if (facing <= 0.1f) return 0.0f;
  // Horizontal edges stay horizontal; the overhead box takes +X as its horizontal.
  const glm::vec3 up(0.0f, 1.0f, 0.0f);
  const glm::vec3 across = std::abs(box.centre.y) > 0.95f
                               ? glm::vec3(1.0f, 0.0f, 0.0f)
                               : glm::normalize(glm::cross(up, box.centre));
  const glm::vec3 along = glm::cross(box.centre, across);
  const glm::vec3 onPlane = dir / facing - box.centre;
  const glm::vec2 p(std::abs(glm::dot(onPlane, across)), std::abs(glm::dot(onPlane, along)));
  const glm::vec2 q = p - box.halfSize + glm::vec2(box.corner);
  const float outside =
      glm::length(glm::max(q, glm::vec2(0.0f))) + std::min(std::max(q.x, q.y), 0.0f) - box.corner;
  return box.radiance * (1.0f - smoothstep(-box.soft, box.soft, outside));
}

}  // namespace

EnvironmentImage makeStudioEnvironment(int width, int height) {
  EnvironmentImage image = makeUniformEnvironment(glm::vec3(0.0f), width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const glm::vec3 dir = equirectDirection((static_cast<float>(x) + 0.5f) / width,
                                              (static_cast<float>(y) + 0.5f) / height);
      float value = room(dir.y);
      for (const Softbox& box : kBoxes) value = std::max(value, softbox(box, dir));
      float* texel = &image.rgb[(static_cast<std::size_t>(y) * width + x) * 3];
      texel[0] = texel[1] = texel[2] = value;
    }
  return image;
}

}  // namespace atelier
