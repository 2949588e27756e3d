#include "gltf_extensions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "atelier/core/file_extension.hpp"

namespace atelier {

namespace {

using nlohmann::json;

constexpr std::uintmax_t kMaxJsonBytes = std::uintmax_t{64} << 20;

// The JSON text of a .gltf, or the JSON chunk of a .glb; empty when it cannot be read.
std::string jsonText(const std::filesystem::path& file) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return {};
  std::ifstream in(file, std::ios::binary);
  char magic[4] = {};
  if (!in.read(magic, 4)) return {};
  if (std::memcmp(magic, "glTF", 4) != 0) {  // text glTF
    if (size > kMaxJsonBytes) return {};
    in.seekg(0);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  }
  std::uint32_t header[4] = {};  // version, length, chunk 0 length, chunk 0 type
  if (!in.read(reinterpret_cast<char*>(header), sizeof header)) return {};
  if (header[3] != 0x4E4F534Au || header[2] > kMaxJsonBytes || header[2] > size) return {};
  std::string text(header[2], '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(text.size()))) return {};
  return text;
}

float finiteOr(const json& j, const char* key, float fallback, float lo, float hi) {
  if (!j.contains(key) || !j[key].is_number()) return fallback;
  const double v = j[key].get<double>();
  return std::isfinite(v) && v >= lo && v <= hi ? static_cast<float>(v) : fallback;
}

glm::vec2 vec2Or(const json& j, const char* key, glm::vec2 fallback) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 2) return fallback;
  const json& a = j[key];
  if (!a[0].is_number() || !a[1].is_number()) return fallback;
  const double x = a[0].get<double>(), y = a[1].get<double>();
  if (!std::isfinite(x) || !std::isfinite(y) || std::abs(x) > 1e6 || std::abs(y) > 1e6)
    return fallback;
  return {static_cast<float>(x), static_cast<float>(y)};
}

std::optional<GltfTextureTransform> transformOf(const json& textureInfo) {
  if (!textureInfo.is_object() || !textureInfo.contains("extensions")) return std::nullopt;
  const json& ext = textureInfo["extensions"];
  if (!ext.is_object() || !ext.contains("KHR_texture_transform")) return std::nullopt;
  const json& t = ext["KHR_texture_transform"];
  if (!t.is_object()) return std::nullopt;
  GltfTextureTransform out;
  out.offset = vec2Or(t, "offset", out.offset);
  out.scale = vec2Or(t, "scale", out.scale);
  out.rotation = finiteOr(t, "rotation", 0.0f, -1e6f, 1e6f);
  if (t.contains("texCoord") && t["texCoord"].is_number_integer()) {
    const auto set = t["texCoord"].get<long long>();
    if (set == 0 || set == 1) out.texCoord = static_cast<int>(set);
  }
  return out;
}

const json* member(const json& j, const char* key) {
  return j.is_object() && j.contains(key) ? &j[key] : nullptr;
}

}  // namespace

bool isGltfFile(const std::filesystem::path& file) {
  const std::string ext = lowerExtension(file);
  return ext == "gltf" || ext == "glb";
}

std::vector<GltfMaterialExtras> readGltfMaterialExtras(const std::filesystem::path& file) {
  // Only the top level's "materials" is kept as it is parsed: meshes, accessors, nodes and
  // animations may be most of 64 MiB, and a DOM of them several times that.
  const json doc = json::parse(
      jsonText(file),
      [](int depth, json::parse_event_t event, const json& parsed) {
        return !(depth == 1 && event == json::parse_event_t::key && parsed != "materials");
      },
      false);
  std::vector<GltfMaterialExtras> out;
  const json* materials = member(doc, "materials");
  if (!materials || !materials->is_array()) return out;
  for (const json& m : *materials) {
    GltfMaterialExtras extras;
    if (m.is_object() && m.contains("name") && m["name"].is_string())
      extras.name = m["name"].get<std::string>();
    const auto set = [&](MapKind kind, const json* info) {
      if (info) extras.transforms[static_cast<std::size_t>(kind)] = transformOf(*info);
    };
    if (const json* pbr = member(m, "pbrMetallicRoughness")) {
      set(MapKind::kBaseColor, member(*pbr, "baseColorTexture"));
      set(MapKind::kMetallicRoughness, member(*pbr, "metallicRoughnessTexture"));
    }
    set(MapKind::kNormal, member(m, "normalTexture"));
    set(MapKind::kOcclusion, member(m, "occlusionTexture"));
    set(MapKind::kEmissive, member(m, "emissiveTexture"));
    if (const json* ext = member(m, "extensions")) {
      if (const json* sg = member(*ext, "KHR_materials_pbrSpecularGlossiness")) {
        set(MapKind::kBaseColor, member(*sg, "diffuseTexture"));
        set(MapKind::kSpecular, member(*sg, "specularGlossinessTexture"));
      }
      if (const json* es = member(*ext, "KHR_materials_emissive_strength"))
        extras.emissiveStrength = finiteOr(*es, "emissiveStrength", 1.0f, 0.0f, 1e4f);
    }
    out.push_back(extras);
  }
  return out;
}

}  // namespace atelier
