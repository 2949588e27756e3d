#include "atelier/core/scene_json.hpp"

namespace atelier {

nlohmann::json describeScene(const Scene& s) {
  nlohmann::json textures = nlohmann::json::array();
  std::size_t found = 0;
  for (const TextureReport& t : s.textureReports) {
    textures.push_back({{"reference", t.reference}, {"found", t.found}});
    found += t.found;
  }
  nlohmann::json materials = nlohmann::json::array();
  for (const Material& m : s.materials)
    materials.push_back(
        {{"name", m.name},
         {"base_color", {m.baseColor.r, m.baseColor.g, m.baseColor.b, m.baseColor.a}},
         {"textured", m.texture >= 0}});
  const Bounds& b = s.bounds;
  return {{"format", s.stats.format},
          {"meshes", s.stats.meshes},
          {"instances", s.stats.instances},
          {"triangles", s.stats.triangles},
          {"skipped_primitives", s.stats.skippedPrimitives},
          {"materials", materials},
          {"textures",
           {{"found", found}, {"missing", s.textureReports.size() - found}, {"list", textures}}},
          {"bounds",
           {{"min", {b.min.x, b.min.y, b.min.z}},
            {"max", {b.max.x, b.max.y, b.max.z}},
            {"center", {b.center.x, b.center.y, b.center.z}},
            {"radius", b.radius}}},
          {"warnings", s.warnings}};
}

}  // namespace atelier
