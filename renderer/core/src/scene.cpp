// What every Scene has, whoever made it (an import, a blob, a generated shape).
#include "atelier/core/scene.hpp"

#include <atomic>

#include "atelier/core/scene_ids.hpp"

namespace atelier {

std::size_t Scene::bytes() const {
  std::size_t total = 1024;
  for (const Mesh& m : meshes)
    total += m.vertices.size() * sizeof(Vertex) + m.indices.size() * sizeof(m.indices[0]);
  for (const TextureImage& t : textures) total += t.rgba.size();
  return total;
}

const char* mapKindName(MapKind kind) {
  static constexpr const char* kNames[kMapKinds] = {
      "base_color", "metallic_roughness", "normal", "occlusion", "emissive", "specular", "opacity"};
  const auto i = static_cast<std::size_t>(kind);
  return i < kMapKinds ? kNames[i] : "unknown";
}

std::uint64_t newSceneId() {
  static std::atomic<std::uint64_t> next{1};
  return next++;
}

}  // namespace atelier
