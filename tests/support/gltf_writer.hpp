#pragma once
// A small glTF 2.0 writer for tests: meshes, PNG textures and raw material JSON written as one
// self-contained .gltf (buffers and images as base64 data URIs), so a test states exactly what
// the file holds and reads back what the importer makes of it.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "atelier/core/image.hpp"

namespace atelier::test {

// One triangle list. Empty optional attributes are left out of the file.
struct MeshData {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uv0;       // glTF convention: (0,0) = the image's first (top) row
  std::vector<glm::vec2> uv1;       // TEXCOORD_1, optional
  std::vector<glm::vec4> tangents;  // TANGENT (xyz, w = bitangent sign), optional
  std::vector<glm::vec4> colors;    // COLOR_0, optional
  std::vector<std::uint32_t> indices;
};

// A square of side `size` in the plane z = `z`, facing +Z (counter-clockwise seen from +Z),
// UV (0,0) at its top-left corner (-x, +y) and (1,1) at its bottom-right.
MeshData makeQuad(float size = 1.0f, float z = 0.0f);
// A sphere of `radius` at the origin: `rings` latitude bands, `segments` longitudes; u runs
// with the longitude, v from the north pole (0) to the south pole (1). Tangents (+u direction)
// when asked.
MeshData makeUvSphere(int rings, int segments, float radius = 1.0f, bool tangents = false);
// An axis-aligned cube of side `size` at the origin, 4 vertices per face, each face's UVs 0-1.
MeshData makeCube(float size = 1.0f);

struct NodeTransform {
  glm::vec3 translation{0.0f};
  glm::vec4 rotation{0.0f, 0.0f, 0.0f, 1.0f};  // quaternion x, y, z, w
  glm::vec3 scale{1.0f};
};

// glTF sampler constants.
inline constexpr int kGlNearest = 9728;
inline constexpr int kGlLinear = 9729;
inline constexpr int kGlRepeat = 10497;
inline constexpr int kGlClampToEdge = 33071;

class GltfBuilder {
 public:
  GltfBuilder();

  // Raw glTF material JSON (any extension): returns its index. Every name under an
  // "extensions" object in it is added to extensionsUsed.
  int addMaterial(nlohmann::json material);
  // A PNG of `rgba` (straight alpha) as an image and a texture with its own sampler: returns
  // the texture index, for {"index": N} in a material.
  int addTexture(const Image& rgba, int wrapS = kGlRepeat, int wrapT = kGlRepeat,
                 int magFilter = kGlLinear, int minFilter = kGlLinear);
  // A mesh of one triangle primitive in `material` (-1: none): returns the mesh index.
  int addMesh(const MeshData& mesh, int material);
  // A root node of the scene showing `mesh`: returns the node index.
  int addNode(int mesh, const NodeTransform& transform = {});
  // Shorthand: a mesh in `material` and a node for it.
  int addObject(const MeshData& mesh, int material, const NodeTransform& transform = {});

  // A clip named `name` (the file's bytes, any) that moves `node` through `translations` at
  // `times` (seconds, ascending) with `interpolation` ("LINEAR", "STEP"): returns its index.
  int addTranslationClip(const std::string& name, int node, const std::vector<float>& times,
                         const std::vector<glm::vec3>& translations,
                         const std::string& interpolation = "LINEAR");

  void useExtension(const std::string& name, bool required = false);

  // The document as it will be written.
  nlohmann::json document() const;
  // Writes the .gltf to `file` (its folder must exist) and returns `file`.
  std::filesystem::path write(const std::filesystem::path& file) const;

 private:
  // target 0: a bufferView without a target (animation data).
  int addAccessor(const void* data, std::size_t bytes, std::size_t count, const char* type,
                  int componentType, int target, const nlohmann::json& min = {},
                  const nlohmann::json& max = {});
  void collectExtensions(const nlohmann::json& value);

  nlohmann::json doc_;
  std::vector<std::uint8_t> buffer_;
};

// RFC 4648 base64 with padding.
std::string base64Encode(const std::uint8_t* data, std::size_t size);

}  // namespace atelier::test
