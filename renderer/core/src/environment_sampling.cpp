// Mips and filtered lookups of equirectangular images.
#include "environment_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "atelier/core/error.hpp"

namespace atelier::envmap {

EnvironmentImage sanitizedCopy(const EnvironmentImage& source) {
  if (source.width <= 0 || source.height <= 0)
    throw Error(ErrorCode::kInvalidArgument, "environment image is empty");
  if (source.rgb.size() != static_cast<std::size_t>(source.width) * source.height * 3)
    throw Error(ErrorCode::kInvalidArgument,
                "environment image has " + std::to_string(source.rgb.size()) +
                    " values, not 3 for each of its " + std::to_string(source.width) + "x" +
                    std::to_string(source.height) + " texels");
  EnvironmentImage out = source;
  for (float& value : out.rgb) value = sanitizeRadiance(value);
  return out;
}

namespace {

// Each texel the mean of a 2x2 block (an odd last row or column is dropped).
EnvironmentImage halve(const EnvironmentImage& in) {
  EnvironmentImage out{std::max(1, in.width / 2), std::max(1, in.height / 2), {}};
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  const auto at = [&in](int x, int y) {
    return &in.rgb[(static_cast<std::size_t>(std::min(y, in.height - 1)) * in.width +
                    std::min(x, in.width - 1)) *
                   3];
  };
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const float *a = at(2 * x, 2 * y), *b = at(2 * x + 1, 2 * y);
      const float *c = at(2 * x, 2 * y + 1), *d = at(2 * x + 1, 2 * y + 1);
      float* o = &out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3];
      for (int k = 0; k < 3; ++k) o[k] = 0.25f * (a[k] + b[k] + c[k] + d[k]);
    }
  return out;
}

}  // namespace

std::vector<EnvironmentImage> mipChain(EnvironmentImage base) {
  std::vector<EnvironmentImage> mips;
  mips.push_back(std::move(base));
  while (mips.back().width > 4 && mips.back().height > 2) mips.push_back(halve(mips.back()));
  return mips;
}

glm::vec3 sampleBilinear(const EnvironmentImage& image, glm::vec2 uv) {
  const int w = image.width, h = image.height;
  const float x = std::clamp(uv.x, 0.0f, 1.0f) * w - 0.5f;
  const float y = std::clamp(uv.y, 0.0f, 1.0f) * h - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float tx = x - fx, ty = y - fy;
  int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  int x1 = x0 + 1, y1 = std::min(y0 + 1, h - 1);
  if (x0 < 0) x0 += w;  // x is in [-0.5, w - 0.5]: one wrap either way is enough
  if (x1 >= w) x1 -= w;
  y0 = std::max(y0, 0);
  const auto texel = [&image, w](int tx_, int ty_) {
    const float* p = &image.rgb[(static_cast<std::size_t>(ty_) * w + tx_) * 3];
    return glm::vec3(p[0], p[1], p[2]);
  };
  const glm::vec3 top = glm::mix(texel(x0, y0), texel(x1, y0), tx);
  const glm::vec3 bottom = glm::mix(texel(x0, y1), texel(x1, y1), tx);
  return glm::mix(top, bottom, ty);
}

glm::vec3 sampleTrilinear(const std::vector<EnvironmentImage>& mips, glm::vec3 dir, float lod) {
  const glm::vec2 uv = equirectUv(dir);
  lod = std::clamp(lod, 0.0f, static_cast<float>(mips.size() - 1));
  const int lower = static_cast<int>(lod);
  const float t = lod - static_cast<float>(lower);
  const glm::vec3 a = sampleBilinear(mips[lower], uv);
  if (t <= 0.0f || lower + 1 >= static_cast<int>(mips.size())) return a;
  return glm::mix(a, sampleBilinear(mips[lower + 1], uv), t);
}

}  // namespace atelier::envmap
