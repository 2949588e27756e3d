#include "gltf_writer.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "atelier/media/png.hpp"

namespace atelier::test {

using nlohmann::json;

namespace {

constexpr int kFloat = 5126;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

template <typename V>
json vecJson(const V& v) {
  json out = json::array();
  for (int i = 0; i < V::length(); ++i) out.push_back(v[i]);
  return out;
}

// POSITION needs its bounds (the spec requires min and max).
std::pair<json, json> bounds(const std::vector<glm::vec3>& positions) {
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::vec3& p : positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  return {vecJson(lo), vecJson(hi)};
}

}  // namespace

std::string base64Encode(const std::uint8_t* data, std::size_t size) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t b0 = data[i];
    const std::uint32_t b1 = i + 1 < size ? data[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < size ? data[i + 2] : 0;
    const std::uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < size ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

MeshData makeQuad(float size, float z) {
  const float h = size / 2;
  MeshData m;
  m.positions = {{-h, h, z}, {h, h, z}, {h, -h, z}, {-h, -h, z}};
  m.normals.assign(4, {0, 0, 1});
  m.uv0 = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 3, 2, 0, 2, 1};  // counter-clockwise seen from +Z
  return m;
}

MeshData makeUvSphere(int rings, int segments, float radius, bool tangents) {
  MeshData m;
  const float pi = std::numbers::pi_v<float>;
  for (int r = 0; r <= rings; ++r) {
    const float v = static_cast<float>(r) / rings, theta = v * pi;
    for (int s = 0; s <= segments; ++s) {
      const float u = static_cast<float>(s) / segments, phi = u * 2 * pi;
      // u grows eastwards seen from outside (+Z towards +X), so the surface is not mirrored.
      const glm::vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta),
                        std::sin(theta) * std::cos(phi));
      m.positions.push_back(n * radius);
      m.normals.push_back(n);
      m.uv0.emplace_back(u, v);
      if (tangents) m.tangents.emplace_back(std::cos(phi), 0, -std::sin(phi), 1);
    }
  }
  const auto at = [&](int r, int s) { return static_cast<std::uint32_t>(r * (segments + 1) + s); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      // Counter-clockwise seen from outside; the pole rows' zero-area halves are skipped.
      if (r != 0) m.indices.insert(m.indices.end(), {at(r, s), at(r + 1, s), at(r, s + 1)});
      if (r != rings - 1)
        m.indices.insert(m.indices.end(), {at(r, s + 1), at(r + 1, s), at(r + 1, s + 1)});
    }
  return m;
}

MeshData makeCube(float size) {
  MeshData m;
  const float h = size / 2;
  // Each face: outward normal n, right axis r and up axis u as seen from outside.
  const glm::vec3 faces[6][3] = {
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}};
  for (const auto& [n, r, u] : faces) {
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    const glm::vec3 c = n * h;
    m.positions.insert(m.positions.end(),
                       {c + (u - r) * h, c + (u + r) * h, c + (r - u) * h, c - (r + u) * h});
    m.normals.insert(m.normals.end(), 4, n);
    m.uv0.insert(m.uv0.end(), {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    m.indices.insert(m.indices.end(), {base, base + 3, base + 2, base, base + 2, base + 1});
  }
  return m;
}

GltfBuilder::GltfBuilder() {
  doc_ = {{"asset", {{"version", "2.0"}, {"generator", "atelier tests/support/gltf_writer"}}},
          {"scene", 0},
          {"scenes", json::array({{{"nodes", json::array()}}})},
          {"nodes", json::array()},
          {"meshes", json::array()},
          {"materials", json::array()},
          {"textures", json::array()},
          {"images", json::array()},
          {"samplers", json::array()},
          {"accessors", json::array()},
          {"bufferViews", json::array()}};
}

int GltfBuilder::addMaterial(json material) {
  collectExtensions(material);
  doc_["materials"].push_back(std::move(material));
  return static_cast<int>(doc_["materials"].size()) - 1;
}

int GltfBuilder::addTexture(const Image& rgba, int wrapS, int wrapT, int magFilter, int minFilter) {
  const std::vector<std::uint8_t> png = encodePng(rgba);
  doc_["images"].push_back(
      {{"uri", "data:image/png;base64," + base64Encode(png.data(), png.size())}});
  doc_["samplers"].push_back(
      {{"wrapS", wrapS}, {"wrapT", wrapT}, {"magFilter", magFilter}, {"minFilter", minFilter}});
  const int image = static_cast<int>(doc_["images"].size()) - 1;
  doc_["textures"].push_back({{"source", image}, {"sampler", image}});
  return static_cast<int>(doc_["textures"].size()) - 1;
}

int GltfBuilder::addAccessor(const void* data, std::size_t bytes, std::size_t count,
                             const char* type, int componentType, int target, const json& min,
                             const json& max) {
  while (buffer_.size() % 4) buffer_.push_back(0);  // every component is 4 bytes
  const std::size_t offset = buffer_.size();
  const auto* p = static_cast<const std::uint8_t*>(data);
  buffer_.insert(buffer_.end(), p, p + bytes);
  json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
  if (target != 0) view["target"] = target;
  doc_["bufferViews"].push_back(std::move(view));
  json accessor = {{"bufferView", doc_["bufferViews"].size() - 1},
                   {"componentType", componentType},
                   {"count", count},
                   {"type", type}};
  if (!min.is_null()) accessor["min"] = min, accessor["max"] = max;
  doc_["accessors"].push_back(std::move(accessor));
  return static_cast<int>(doc_["accessors"].size()) - 1;
}

int GltfBuilder::addMesh(const MeshData& mesh, int material) {
  const std::size_t n = mesh.positions.size();
  const auto check = [&](std::size_t size, const char* what) {
    if (size != 0 && size != n)
      throw std::invalid_argument(std::string("gltf_writer: ") + what + " count differs");
  };
  check(mesh.normals.size(), "normal");
  check(mesh.uv0.size(), "uv0");
  check(mesh.uv1.size(), "uv1");
  check(mesh.tangents.size(), "tangent");
  check(mesh.colors.size(), "colour");
  json attributes;
  const auto [lo, hi] = bounds(mesh.positions);
  attributes["POSITION"] = addAccessor(mesh.positions.data(), n * sizeof(glm::vec3), n, "VEC3",
                                       kFloat, kArrayBuffer, lo, hi);
  const auto add = [&](const char* name, const auto& values, const char* type) {
    if (values.empty()) return;
    using V = typename std::decay_t<decltype(values)>::value_type;
    attributes[name] = addAccessor(values.data(), n * sizeof(V), n, type, kFloat, kArrayBuffer);
  };
  add("NORMAL", mesh.normals, "VEC3");
  add("TEXCOORD_0", mesh.uv0, "VEC2");
  add("TEXCOORD_1", mesh.uv1, "VEC2");
  add("TANGENT", mesh.tangents, "VEC4");
  add("COLOR_0", mesh.colors, "VEC4");
  json primitive = {
      {"attributes", attributes},
      {"indices", addAccessor(mesh.indices.data(), mesh.indices.size() * 4, mesh.indices.size(),
                              "SCALAR", kUnsignedInt, kElementArrayBuffer)}};
  if (material >= 0) primitive["material"] = material;
  doc_["meshes"].push_back({{"primitives", json::array({primitive})}});
  return static_cast<int>(doc_["meshes"].size()) - 1;
}

int GltfBuilder::addNode(int mesh, const NodeTransform& t) {
  doc_["nodes"].push_back({{"mesh", mesh},
                           {"translation", vecJson(t.translation)},
                           {"rotation", vecJson(t.rotation)},
                           {"scale", vecJson(t.scale)}});
  const int node = static_cast<int>(doc_["nodes"].size()) - 1;
  doc_["scenes"][0]["nodes"].push_back(node);
  return node;
}

int GltfBuilder::addObject(const MeshData& mesh, int material, const NodeTransform& transform) {
  return addNode(addMesh(mesh, material), transform);
}

int GltfBuilder::addTranslationClip(const std::string& name, int node,
                                    const std::vector<float>& times,
                                    const std::vector<glm::vec3>& translations,
                                    const std::string& interpolation) {
  if (times.empty() || times.size() != translations.size())
    throw std::invalid_argument("gltf_writer: a clip needs one translation per key time");
  const int input =
      addAccessor(times.data(), times.size() * sizeof(float), times.size(), "SCALAR", kFloat, 0,
                  json::array({times.front()}), json::array({times.back()}));
  const int output = addAccessor(translations.data(), translations.size() * sizeof(glm::vec3),
                                 translations.size(), "VEC3", kFloat, 0);
  doc_["animations"].push_back(
      {{"name", name},
       {"samplers", {{{"input", input}, {"output", output}, {"interpolation", interpolation}}}},
       {"channels", {{{"sampler", 0}, {"target", {{"node", node}, {"path", "translation"}}}}}}});
  return static_cast<int>(doc_["animations"].size()) - 1;
}

void GltfBuilder::useExtension(const std::string& name, bool required) {
  const auto addTo = [&](json& names) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  };
  addTo(doc_["extensionsUsed"]);
  if (required) addTo(doc_["extensionsRequired"]);
}

void GltfBuilder::collectExtensions(const json& value) {
  if (value.is_object()) {
    for (const auto& [key, child] : value.items()) {
      if (key == "extensions" && child.is_object())
        for (const auto& [name, _] : child.items()) useExtension(name);
      collectExtensions(child);
    }
  } else if (value.is_array()) {
    for (const json& child : value) collectExtensions(child);
  }
}

json GltfBuilder::document() const {
  json doc = doc_;
  doc["buffers"] = json::array({{{"byteLength", buffer_.size()},
                                 {"uri", "data:application/octet-stream;base64," +
                                             base64Encode(buffer_.data(), buffer_.size())}}});
  // Empty arrays are invalid glTF ("minItems": 1).
  for (auto it = doc.begin(); it != doc.end();)
    it = it->is_array() && it->empty() ? doc.erase(it) : std::next(it);
  return doc;
}

std::filesystem::path GltfBuilder::write(const std::filesystem::path& file) const {
  std::ofstream out(file, std::ios::binary);
  out << document().dump(1);
  if (!out.flush()) throw std::runtime_error("gltf_writer: cannot write " + file.string());
  return file;
}

}  // namespace atelier::test
