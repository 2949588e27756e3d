#include <cmath>

#include "atelier/core/error.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/core/scene_ids.hpp"

namespace atelier {

std::shared_ptr<Scene> makeMeshScene(const std::string& name, Mesh mesh, const Material& material,
                                     const Bounds& bounds) {
  auto scene = std::make_shared<Scene>();
  scene->id = newSceneId();
  scene->source = "generated:" + name;
  scene->stats.format = "generated";
  scene->stats.meshes = scene->stats.instances = 1;
  scene->stats.triangles = mesh.indices.size() / 3;
  scene->meshes.push_back(std::move(mesh));
  scene->instances.push_back({0, glm::dmat4(1.0)});
  scene->materials.push_back(material);
  scene->bounds = bounds;
  return scene;
}

std::shared_ptr<const Scene> makeSphereScene(int rings, int segments, const Material& material) {
  if (rings < 2 || segments < 3 || rings > 4096 || segments > 8192)
    throw Error(ErrorCode::kInvalidArgument,
                "a sphere needs 2-4096 rings and 3-8192 segments, got " + std::to_string(rings) +
                    " and " + std::to_string(segments));
  Mesh mesh;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= segments; ++s) {  // the seam column is doubled for its own uv
      const double theta = M_PI * r / rings, phi = 2 * M_PI * s / segments;
      const glm::vec3 p(std::sin(theta) * std::cos(phi), std::cos(theta),
                        std::sin(theta) * std::sin(phi));
      mesh.vertices.push_back({p,
                               p,
                               {static_cast<float>(s) / segments, static_cast<float>(r) / rings},
                               glm::vec4(1.0f)});
    }
  const auto at = [&](int r, int s) { return static_cast<std::uint32_t>(r * (segments + 1) + s); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {  // the pole rows have one triangle per quad
      if (r > 0)
        mesh.indices.insert(mesh.indices.end(), {at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      if (r < rings - 1)
        mesh.indices.insert(mesh.indices.end(), {at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  return makeMeshScene("sphere", std::move(mesh), material,
                       {glm::dvec3(-1.0), glm::dvec3(1.0), glm::dvec3(0.0), 1.0});
}

}  // namespace atelier
