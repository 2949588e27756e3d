#pragma once
// CPU-side scene data imported from a model file. Immutable after import: a Scene is shared as
// std::shared_ptr<const Scene> across threads and uploaded to each GL context separately.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace atelier {

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec2 uv;     // (0,0) = first texel of the first row of the texture image
  glm::vec4 color;  // vertex colour, (1,1,1,1) when the file has none
};

enum class WrapMode { kRepeat, kMirroredRepeat, kClampToEdge };

struct TextureImage {
  std::string source;  // resolved file path or "embedded:N", for reports
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // rows top to bottom, sRGB-encoded colour
};

struct Material {
  std::string name;
  glm::vec4 baseColor{0.8f, 0.8f, 0.8f, 1.0f};  // linear; multiplies the texture
  glm::vec3 specularColor{0.25f};
  float shininess = 32.0f;
  int texture = -1;  // index into Scene::textures, -1 = none
  WrapMode wrapU = WrapMode::kRepeat;
  WrapMode wrapV = WrapMode::kRepeat;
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
