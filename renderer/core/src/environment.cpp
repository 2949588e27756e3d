// The equirectangular mapping, the uniform environment and the content key.
#include "atelier/core/environment.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "atelier/core/error.hpp"
#include "environment_sampling.hpp"

namespace atelier {

namespace {
constexpr float kPi = 3.14159265358979f;
}  // namespace

float sanitizeRadiance(float value) {
  if (!(value > 0.0f)) return 0.0f;  // NaN too
  return value < kMaxRadiance ? value : kMaxRadiance;
}

glm::vec3 equirectDirection(float u, float v) {
  const float phi = (u - 0.5f) * 2.0f * kPi, theta = v * kPi;
  const float s = std::sin(theta);
  return {s * std::sin(phi), std::cos(theta), -s * std::cos(phi)};
}

glm::vec2 equirectUv(glm::vec3 dir) {
  const float len = glm::length(dir);
  const float y = len > 0.0f ? dir.y / len : 1.0f;
  const float phi = std::atan2(dir.x, -dir.z);
  return {phi / (2.0f * kPi) + 0.5f, std::acos(std::clamp(y, -1.0f, 1.0f)) / kPi};
}

EnvironmentImage makeUniformEnvironment(glm::vec3 radiance, int width, int height) {
  if (width <= 0 || height <= 0)
    throw Error(ErrorCode::kInvalidArgument, "environment size must be positive, not " +
                                                 std::to_string(width) + "x" +
                                                 std::to_string(height));
  EnvironmentImage image{width, height, {}};
  image.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    image.rgb[i] = radiance.r;
    image.rgb[i + 1] = radiance.g;
    image.rgb[i + 2] = radiance.b;
  }
  return image;
}

std::uint64_t environmentKey(const EnvironmentImage& image) {
  std::uint64_t hash = 14695981039346656037ull;
  const auto mix = [&hash](const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  };
  const std::int32_t dims[2] = {image.width, image.height};
  mix(dims, sizeof dims);
  mix(image.rgb.data(), image.rgb.size() * sizeof(float));
  return hash;
}

EnvironmentImage resampleEnvironment(const EnvironmentImage& image, int width, int height) {
  if (image.width == width && image.height == height) return image;
  EnvironmentImage out{width, height,
                       std::vector<float>(static_cast<std::size_t>(width) * height * 3)};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const glm::vec3 c = envmap::sampleBilinear(
          image, {(static_cast<float>(x) + 0.5f) / static_cast<float>(width),
                  (static_cast<float>(y) + 0.5f) / static_cast<float>(height)});
      float* p = &out.rgb[(static_cast<std::size_t>(y) * width + x) * 3];
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
    }
  return out;
}

}  // namespace atelier
