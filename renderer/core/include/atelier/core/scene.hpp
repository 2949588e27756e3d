#pragma once
// CPU-side scene data imported from a model file. Immutable after import: a Scene is shared as
// std::shared_ptr<const Scene> across threads and uploaded to each GL context separately.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "atelier/core/animation_summary.hpp"

namespace atelier {

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec2 uv;     // set 0; (0,0) = first texel of the first row of the texture image
  glm::vec4 color;  // vertex colour, (1,1,1,1) when the file has none
  // Unit tangent along +u and, in w, the bitangent's sign (bitangent = cross(normal, tangent)
  // * w, glTF's convention; it points up the image). (0,0,0,0) when the mesh has none: shaders
  // then build the frame from screen-space derivatives.
  glm::vec4 tangent{0.0f};
  glm::vec2 uv1{0.0f};  // set 1 (glTF TEXCOORD_1); a copy of set 0 when the file has one set
};

enum class WrapMode : std::uint8_t { kRepeat, kMirroredRepeat, kClampToEdge };

struct TextureImage {
  std::string source;  // resolved file path or "embedded:N", for reports
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // rows top to bottom
  bool srgb = true;  // colour (base, emissive) is sRGB-encoded; data maps (normals, ...) linear
};

enum class AlphaMode : std::uint8_t { kOpaque, kMask, kBlend };

// Which terms the file wrote: every format is mapped to one metallic-roughness model
// (scene_import's materialFromAssimp), this says from what.
enum class MaterialModel : std::uint8_t { kMetallicRoughness, kSpecularGlossiness, kPhong };

// One texture as a material uses it. Other formats' UV transforms (3DS, FBX) are baked into
// the UV sets by the importer; glTF's KHR_texture_transform is kept here, per texture.
struct TextureSlot {
  int image = -1;  // index into Scene::textures, -1 = none
  int uvSet = 0;   // 0 or 1 (Vertex::uv, Vertex::uv1)
  WrapMode wrapU = WrapMode::kRepeat;
  WrapMode wrapV = WrapMode::kRepeat;
  // KHR_texture_transform: uv' = Translation(offset) * Rotation(rotation) * Scale(scale) * uv.
  bool transformed = false;
  glm::vec2 offset{0.0f};
  glm::vec2 scale{1.0f};
  float rotation = 0.0f;  // radians
  bool used() const { return image >= 0; }
};

// The maps a material may have; also the texture units shaders bind them on (material.glsl).
enum class MapKind : std::uint8_t {
  kBaseColor,          // sRGB RGBA: multiplies baseColor
  kMetallicRoughness,  // linear: G multiplies roughness, B metallic
  kNormal,             // linear: tangent-space normal, or heights when heightBump
  kOcclusion,          // linear: R
  kEmissive,           // sRGB: multiplies emissive
  kSpecular,           // sRGB: RGB multiplies specularColor, A the glossiness (1 - roughness)
  kOpacity,            // linear: R multiplies alpha (OBJ map_d, FBX/COLLADA transparency maps)
};
inline constexpr std::size_t kMapKinds = 7;
// Their names in reports (atelier info, the API): "base_color", "metallic_roughness", ...
const char* mapKindName(MapKind kind);

// A physically based material (glTF 2.0 metallic-roughness), whatever the file's format.
struct Material {
  std::string name;
  MaterialModel model = MaterialModel::kMetallicRoughness;
  glm::vec4 baseColor{0.8f, 0.8f, 0.8f, 1.0f};  // linear RGB + alpha; multiplies the map
  float metallic = 0.0f;                        // multiplies the map's blue channel
  float roughness = 0.5f;                       // perceptual; multiplies the map's green
  glm::vec3 specularColor{0.04f};  // a dielectric's reflectance at normal incidence (F0)
  glm::vec3 emissive{0.0f};        // linear, any strength folded in; multiplies the map
  float normalScale = 1.0f;        // scales the normal map's x and y (or a height map's bumps)
  float occlusionStrength = 1.0f;  // 0 = no occlusion, 1 = the map's full value
  float alphaCutoff = 0.5f;        // kMask: alpha below it is cut out
  AlphaMode alphaMode = AlphaMode::kOpaque;
  bool doubleSided = true;  // false: back faces are not drawn (glTF's default)
  bool unlit = false;       // KHR_materials_unlit: the base colour as is, no lighting
  bool heightBump = false;  // normalMap holds heights (OBJ bump), not tangent-space normals
  std::array<TextureSlot, kMapKinds> maps;  // by MapKind
  TextureSlot& map(MapKind k) { return maps[static_cast<std::size_t>(k)]; }
  const TextureSlot& map(MapKind k) const { return maps[static_cast<std::size_t>(k)]; }
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  // triangles; every index < vertices.size()
  int material = 0;                    // index into Scene::materials
};

// One placement of a mesh: file nodes that reference the same mesh give several instances.
struct Instance {
  int mesh = 0;
  glm::dmat4 transform{1.0};  // mesh space -> world space (Y up), double for large offsets
};

struct Bounds {
  glm::dvec3 min{0.0};
  glm::dvec3 max{0.0};
  glm::dvec3 center{0.0};  // bounding-sphere centre (centre of the box)
  double radius = 0.0;     // smallest sphere around `center` holding every drawn vertex
};

// A texture reference the importer could not satisfy, or something it skipped.
struct TextureReport {
  std::string reference;  // as written in the file
  std::string resolved;   // the file used, empty when missing
  bool found = false;
};

// A file the import read, or looked for and did not find: what a model's content key covers.
struct SourceFile {
  std::string path;  // relative to the model file's folder, '/'-separated ("tex/a.png")
  bool found = false;
  std::uint64_t bytes = 0;
  std::int64_t mtimeNs = 0;  // Unix ns at import: a cache sees "unchanged" without re-hashing
  std::string sha256;        // of the bytes; empty when missing
};

struct SceneStats {
  std::string format;  // file extension, lower case ("obj", "glb", ...)
  std::size_t meshes = 0;
  std::size_t instances = 0;
  std::size_t triangles = 0;          // drawn triangles, instances counted
  std::size_t skippedPrimitives = 0;  // points/lines/degenerate triangles dropped
};

struct Scene {
  std::uint64_t id = 0;  // unique per import in this process; keys per-context GPU caches
  std::filesystem::path source;
  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<Material> materials;  // never empty
  std::vector<TextureImage> textures;
  std::vector<TextureReport> textureReports;
  std::vector<std::string> warnings;  // one line each: missing textures, skipped data
  Bounds bounds;
  SceneStats stats;
  AnimationSummary animation;  // clips, skins and morph targets the file holds (not drawn)
  // The model file first, then every companion the import opened or probed (buffers, .mtl,
  // textures), and contentKeyOf(sources): the same bytes give the same key wherever the files
  // live and whatever their dates (source_files.hpp).
  std::vector<SourceFile> sources;
  std::string contentKey;

  // Memory the scene holds (vertices, indices, decoded textures): what caches charge for it.
  std::size_t bytes() const;
};

// A scene of one mesh drawn once, in `material`, with the given bounds (exact, so generated
// shapes frame as their maths says): what makeSphereScene and the tests' generated shapes share.
// `name` becomes the source "generated:NAME".
std::shared_ptr<Scene> makeMeshScene(const std::string& name, Mesh mesh, const Material& material,
                                     const Bounds& bounds);

// A UV sphere of radius 1 at the origin, 2 x (rings - 1) x segments triangles, in `material`:
// a model without a file (the server's warm-up, benchmarks,
// tests). Throws Error(kInvalidArgument) outside 2-4096 rings or 3-8192 segments.
std::shared_ptr<const Scene> makeSphereScene(int rings, int segments,
                                             const Material& material = {});

}  // namespace atelier
