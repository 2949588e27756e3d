// Every format's material terms mapped to one metallic-roughness model.
#include "material_import.hpp"

#include <assimp/GltfMaterial.h>
#include <assimp/material.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "atelier/core/finite.hpp"

namespace atelier {

namespace {

// A number property within [lo, hi], or nothing.
std::optional<float> number(const aiMaterial& m, const char* key, unsigned type, unsigned index,
                            float lo, float hi) {
  float v = 0.0f;
  if (m.Get(key, type, index, v) != AI_SUCCESS || !finite(v) || v < lo || v > hi)
    return std::nullopt;
  return v;
}

std::optional<glm::vec3> colour(const aiMaterial& m, const char* key, unsigned type,
                                unsigned index) {
  aiColor3D c;
  if (m.Get(key, type, index, c) != AI_SUCCESS) return std::nullopt;
  const glm::vec3 v(c.r, c.g, c.b);
  if (!finite(v)) return std::nullopt;
  return glm::clamp(v, 0.0f, 1e4f);
}

WrapMode wrapFrom(int mode) {
  switch (mode) {
    case aiTextureMapMode_Mirror: return WrapMode::kMirroredRepeat;
    case aiTextureMapMode_Clamp:
    case aiTextureMapMode_Decal: return WrapMode::kClampToEdge;
    default: return WrapMode::kRepeat;
  }
}

// The first texture of `type`, as a slot (image -1 when there is none or it is missing).
TextureSlot slot(const aiMaterial& m, aiTextureType type, bool srgb, const TextureLoader& load) {
  TextureSlot s;
  aiString path;
  if (m.GetTextureCount(type) == 0 || m.GetTexture(type, 0, &path) != AI_SUCCESS ||
      path.length == 0)
    return s;
  int mode = aiTextureMapMode_Wrap;
  if (m.Get(AI_MATKEY_MAPPINGMODE_U(type, 0), mode) == AI_SUCCESS) s.wrapU = wrapFrom(mode);
  mode = aiTextureMapMode_Wrap;
  if (m.Get(AI_MATKEY_MAPPINGMODE_V(type, 0), mode) == AI_SUCCESS) s.wrapV = wrapFrom(mode);
  int uvSet = 0;
  if (m.Get(AI_MATKEY_UVWSRC(type, 0), uvSet) == AI_SUCCESS && (uvSet == 0 || uvSet == 1))
    s.uvSet = uvSet;
  s.image = load(path.C_Str(), srgb);
  return s;
}

bool isGltf(const std::string& format) {
  return format == "gltf" || format == "glb";
}

// glTF: metallic-roughness, or KHR_materials_pbrSpecularGlossiness mapped onto it.
void readGltf(const aiMaterial& m, Material& out, const TextureLoader& load) {
  out.metallic = 1.0f;  // glTF's defaults
  out.roughness = 1.0f;
  out.doubleSided = false;
  if (auto c = colour(m, AI_MATKEY_BASE_COLOR)) out.baseColor = glm::vec4(*c, 1.0f);
  aiColor4D base;
  if (m.Get(AI_MATKEY_BASE_COLOR, base) == AI_SUCCESS && finite(base.a))
    out.baseColor.a = std::clamp(base.a, 0.0f, 1.0f);
  if (auto v = number(m, AI_MATKEY_METALLIC_FACTOR, 0.0f, 1.0f)) out.metallic = *v;
  if (auto v = number(m, AI_MATKEY_ROUGHNESS_FACTOR, 0.0f, 1.0f)) out.roughness = *v;
  out.map(MapKind::kBaseColor) = slot(m, aiTextureType_BASE_COLOR, true, load);
  if (!out.map(MapKind::kBaseColor).used())
    out.map(MapKind::kBaseColor) = slot(m, aiTextureType_DIFFUSE, true, load);
  out.map(MapKind::kMetallicRoughness) =
      slot(m, aiTextureType_UNKNOWN, false, load);  // Assimp's slot for glTF's metal-rough map
  if (!out.map(MapKind::kMetallicRoughness).used())
    out.map(MapKind::kMetallicRoughness) = slot(m, aiTextureType_METALNESS, false, load);

  // Specular-glossiness: the diffuse colour is the base colour, the specular colour the F0 of
  // a "dielectric" (metallic 0), roughness = 1 - glossiness: exact for the shading we do.
  if (auto gloss = number(m, AI_MATKEY_GLOSSINESS_FACTOR, 0.0f, 1.0f)) {
    out.model = MaterialModel::kSpecularGlossiness;
    out.metallic = 0.0f;
    out.roughness = 1.0f - *gloss;
    aiColor4D diffuse;
    if (m.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS &&
        finite(glm::vec3(diffuse.r, diffuse.g, diffuse.b)) && finite(diffuse.a))
      out.baseColor = glm::clamp(glm::vec4(diffuse.r, diffuse.g, diffuse.b, diffuse.a), 0.0f, 1.0f);
    out.specularColor = glm::vec3(1.0f);
    if (auto s = colour(m, AI_MATKEY_COLOR_SPECULAR)) out.specularColor = glm::min(*s, 1.0f);
    out.map(MapKind::kMetallicRoughness) = {};
    out.map(MapKind::kBaseColor) = slot(m, aiTextureType_DIFFUSE, true, load);
    out.map(MapKind::kSpecular) = slot(m, aiTextureType_SPECULAR, true, load);
  }

  out.map(MapKind::kNormal) = slot(m, aiTextureType_NORMALS, false, load);
  if (auto v = number(m, AI_MATKEY_GLTF_TEXTURE_SCALE(aiTextureType_NORMALS, 0), -100.0f, 100.0f))
    out.normalScale = *v;
  out.map(MapKind::kOcclusion) = slot(m, aiTextureType_LIGHTMAP, false, load);
  if (!out.map(MapKind::kOcclusion).used())
    out.map(MapKind::kOcclusion) = slot(m, aiTextureType_AMBIENT_OCCLUSION, false, load);
  if (auto v = number(m, AI_MATKEY_GLTF_TEXTURE_STRENGTH(aiTextureType_LIGHTMAP, 0), 0.0f, 1.0f))
    out.occlusionStrength = *v;

  aiString alphaMode;
  if (m.Get(AI_MATKEY_GLTF_ALPHAMODE, alphaMode) == AI_SUCCESS) {
    const std::string mode = alphaMode.C_Str();
    if (mode == "MASK") out.alphaMode = AlphaMode::kMask;
    if (mode == "BLEND") out.alphaMode = AlphaMode::kBlend;
  }
  if (auto v = number(m, AI_MATKEY_GLTF_ALPHACUTOFF, 0.0f, 1.0f)) out.alphaCutoff = *v;
  int twoSided = 0;
  if (m.Get(AI_MATKEY_TWOSIDED, twoSided) == AI_SUCCESS) out.doubleSided = twoSided != 0;
  int unlit = 0;
  int shading = 0;
  // KHR_materials_unlit: the shading model (Assimp 5.1+) or the older "$mat.gltf.unlit" key.
  out.unlit =
      (m.Get("$mat.gltf.unlit", 0, 0, unlit) == AI_SUCCESS && unlit != 0) ||
      (m.Get(AI_MATKEY_SHADING_MODEL, shading) == AI_SUCCESS && shading == aiShadingMode_Unlit);
}

// OBJ, FBX, COLLADA, 3DS, ...: Phong terms. The specular colour Ks and exponent Ns become a
// dielectric's F0 and roughness with the same highlight peak and width under normalised
// Blinn-Phong ((n + 8) / 8 x Ks' = Ks at the peak, n = 2 / roughness^4 - 2).
void readPhong(const aiMaterial& m, Material& out, const TextureLoader& load) {
  out.model = MaterialModel::kPhong;
  aiColor4D c;
  if (m.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS && finite(glm::vec3(c.r, c.g, c.b)))
    out.baseColor = glm::vec4(glm::clamp(glm::vec3(c.r, c.g, c.b), 0.0f, 1.0f), 1.0f);
  if (auto v = number(m, AI_MATKEY_OPACITY, 0.0f, 1.0f); v && *v > 0.0f) out.baseColor.a = *v;
  float shininess = 32.0f;
  if (auto v = number(m, AI_MATKEY_SHININESS, 1.0f, 1e6f)) shininess = std::min(*v, 4096.0f);
  out.roughness = std::clamp(std::pow(2.0f / (shininess + 2.0f), 0.25f), 0.02f, 1.0f);
  if (auto ks = colour(m, AI_MATKEY_COLOR_SPECULAR)) {
    float strength = 1.0f;
    if (auto v = number(m, AI_MATKEY_SHININESS_STRENGTH, 0.0f, 100.0f)) strength = *v;
    out.specularColor = glm::min(*ks * strength * 8.0f / (shininess + 8.0f), 1.0f);
  }
  // A Phong file that also carries PBR factors (FBX from PBR tools, Assimp's own exports).
  if (auto metal = number(m, AI_MATKEY_METALLIC_FACTOR, 0.0f, 1.0f))
    if (auto rough = number(m, AI_MATKEY_ROUGHNESS_FACTOR, 0.0f, 1.0f)) {
      out.model = MaterialModel::kMetallicRoughness;
      out.metallic = *metal;
      out.roughness = *rough;
      out.specularColor = glm::vec3(0.04f);
    }
  out.map(MapKind::kBaseColor) = slot(m, aiTextureType_DIFFUSE, true, load);
  if (!out.map(MapKind::kBaseColor).used())
    out.map(MapKind::kBaseColor) = slot(m, aiTextureType_BASE_COLOR, true, load);
  out.map(MapKind::kSpecular) = slot(m, aiTextureType_SPECULAR, true, load);
  out.map(MapKind::kNormal) = slot(m, aiTextureType_NORMALS, false, load);
  if (!out.map(MapKind::kNormal).used()) {  // OBJ's bump / map_Bump, 3DS's bump: heights
    out.map(MapKind::kNormal) = slot(m, aiTextureType_HEIGHT, false, load);
    out.heightBump = out.map(MapKind::kNormal).used();
  }
  if (auto v = number(m, AI_MATKEY_BUMPSCALING, -100.0f, 100.0f)) out.normalScale = *v;
  out.map(MapKind::kOpacity) = slot(m, aiTextureType_OPACITY, false, load);
  // A transparency map is most often a cut-out (leaves, fences); a uniform opacity below 1 is
  // glass or a veil.
  if (out.map(MapKind::kOpacity).used())
    out.alphaMode = AlphaMode::kMask;
  else if (out.baseColor.a < 1.0f)
    out.alphaMode = AlphaMode::kBlend;
  // Phong formats rarely say how they are wound: every face is drawn (doubleSided stays true).
}

}  // namespace

Material materialFromAssimp(const aiMaterial& m, const std::string& format,
                            const TextureLoader& loadTexture) {
  Material out;
  aiString name;
  if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) out.name = name.C_Str();
  if (isGltf(format))
    readGltf(m, out, loadTexture);
  else
    readPhong(m, out, loadTexture);
  if (auto e = colour(m, AI_MATKEY_COLOR_EMISSIVE)) out.emissive = *e;
  if (auto v = number(m, AI_MATKEY_EMISSIVE_INTENSITY, 0.0f, 1e4f)) out.emissive *= *v;
  out.map(MapKind::kEmissive) = slot(m, aiTextureType_EMISSIVE, true, loadTexture);
  // An emissive map with a black factor would add nothing: Phong files often leave Ke at 0 and
  // expect map_Ke to show.
  if (out.map(MapKind::kEmissive).used() && out.emissive == glm::vec3(0.0f) && !isGltf(format))
    out.emissive = glm::vec3(1.0f);
  return out;
}

}  // namespace atelier
