#include "environment_textures.hpp"

#include <algorithm>
#include <cmath>
#include <list>
#include <mutex>
#include <utility>
#include <vector>

namespace atelier {

namespace {

void setFiltering(GLenum target) {
  glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_REPEAT);  // u wraps round the sphere
  glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  if (target == GL_TEXTURE_3D) glTexParameteri(target, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
}

}  // namespace

std::shared_ptr<const PrefilteredEnvironment> prefilteredFor(const EnvironmentImage& source,
                                                             std::uint64_t key) {
  static std::mutex mutex;
  static std::list<std::pair<std::uint64_t, std::shared_ptr<const PrefilteredEnvironment>>> kept;
  constexpr std::size_t kKept = 4;
  {
    std::lock_guard lock(mutex);
    for (auto it = kept.begin(); it != kept.end(); ++it)
      if (it->first == key) {
        kept.splice(kept.begin(), kept, it);
        return kept.front().second;
      }
  }
  auto maps = std::make_shared<const PrefilteredEnvironment>(prefilterEnvironment(source));
  std::lock_guard lock(mutex);
  kept.emplace_front(key, maps);
  if (kept.size() > kKept) kept.pop_back();
  return maps;
}

EnvironmentTextures uploadEnvironment(const PrefilteredEnvironment& maps) {
  EnvironmentTextures t;
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  t.irradiance = gl::makeTexture();
  glBindTexture(GL_TEXTURE_2D, t.irradiance.id());
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB16F, maps.irradiance.width, maps.irradiance.height, 0,
               GL_RGB, GL_FLOAT, maps.irradiance.rgb.data());
  setFiltering(GL_TEXTURE_2D);

  const EnvironmentImage& top = maps.specular.front();
  t.layers = static_cast<int>(maps.specular.size());
  t.specular = gl::makeTexture();
  // A 3D texture, not an array: linear filtering across its slices blends two roughness levels
  // in one fetch (an array's layer is chosen, never filtered: two fetches and a mix).
  glBindTexture(GL_TEXTURE_3D, t.specular.id());
  glTexImage3D(GL_TEXTURE_3D, 0, GL_RGB16F, top.width, top.height, t.layers, 0, GL_RGB, GL_FLOAT,
               nullptr);
  for (int i = 0; i < t.layers; ++i) {
    const EnvironmentImage level =
        resampleEnvironment(maps.specular[static_cast<std::size_t>(i)], top.width, top.height);
    glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, i, top.width, top.height, 1, GL_RGB, GL_FLOAT,
                    level.rgb.data());
  }
  setFiltering(GL_TEXTURE_3D);
  gl::checkError("uploading an environment");
  return t;
}

gl::Texture uploadBrdfLut() {
  static const std::vector<glm::vec2> lut = makeBrdfLut(kBrdfLutSize);  // every context's
  const int size = kBrdfLutSize;
  gl::Texture tex = gl::makeTexture();
  glBindTexture(GL_TEXTURE_2D, tex.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RG16F, size, size, 0, GL_RG, GL_FLOAT, lut.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl::checkError("uploading the BRDF table");
  return tex;
}

}  // namespace atelier
