#include "atelier/core/scene_json.hpp"

namespace atelier {

namespace {

const char* modelName(MaterialModel m) {
  switch (m) {
    case MaterialModel::kSpecularGlossiness: return "specular-glossiness";
    case MaterialModel::kPhong: return "phong";
    default: return "metallic-roughness";
  }
}

const char* alphaModeName(AlphaMode m) {
  switch (m) {
    case AlphaMode::kMask: return "mask";
    case AlphaMode::kBlend: return "blend";
    default: return "opaque";
  }
}

}  // namespace

nlohmann::json describeMaterial(const Material& m) {
  nlohmann::json maps = nlohmann::json::array();
  for (std::size_t k = 0; k < kMapKinds; ++k)
    if (m.maps[k].used()) maps.push_back(mapKindName(static_cast<MapKind>(k)));
  nlohmann::json out = {
      {"name", m.name},
      {"model", modelName(m.model)},
      {"base_color", {m.baseColor.r, m.baseColor.g, m.baseColor.b, m.baseColor.a}},
      {"metallic", m.metallic},
      {"roughness", m.roughness},
      {"emissive", {m.emissive.r, m.emissive.g, m.emissive.b}},
      {"maps", maps},
      {"alpha_mode", alphaModeName(m.alphaMode)},
      {"double_sided", m.doubleSided},
      {"unlit", m.unlit},
      {"textured", m.map(MapKind::kBaseColor).used()}};
  if (m.alphaMode == AlphaMode::kMask) out["alpha_cutoff"] = m.alphaCutoff;
  return out;
}

nlohmann::json describeScene(const Scene& s) {
  nlohmann::json textures = nlohmann::json::array();
  std::size_t found = 0;
  for (const TextureReport& t : s.textureReports) {
    textures.push_back({{"reference", t.reference}, {"found", t.found}});
    found += t.found;
  }
  nlohmann::json materials = nlohmann::json::array();
  for (const Material& m : s.materials) materials.push_back(describeMaterial(m));
  nlohmann::json files = nlohmann::json::array();
  for (const SourceFile& f : s.sources)
    files.push_back(f.found ? nlohmann::json{{"path", f.path},
                                             {"found", true},
                                             {"bytes", f.bytes},
                                             {"sha256", f.sha256}}
                            : nlohmann::json{{"path", f.path}, {"found", false}});
  nlohmann::json clips = nlohmann::json::array();
  for (const AnimationClip& c : s.animation.clips)
    clips.push_back({{"name", c.name},
                     {"duration_s", c.durationSeconds},
                     {"channels", c.channels},
                     {"morph_channels", c.morphChannels},
                     {"keys", c.keys}});
  const Bounds& b = s.bounds;
  return {{"format", s.stats.format},
          {"animations", clips},
          {"unlisted_animations", s.animation.unlistedClips},
          {"skins", {{"meshes", s.animation.skinnedMeshes}, {"joints", s.animation.joints}}},
          {"morph_targets", s.animation.morphTargets},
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
          {"warnings", s.warnings},
          {"files", files},
          {"content_key", s.contentKey}};
}

}  // namespace atelier
