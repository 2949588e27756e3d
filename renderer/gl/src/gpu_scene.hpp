#pragma once
// A Scene's meshes and textures uploaded to one GL context.
#include <functional>
#include <limits>
#include <vector>

#include "atelier/core/scene.hpp"
#include "gl_resources.hpp"

namespace atelier {

struct GpuMesh {
  gl::VertexArray vao;
  gl::Buffer vertices;
  gl::Buffer indices;
  GLsizei indexCount = 0;
  glm::dvec3 center{0.0};  // of its vertices' box: BLEND draws sort by its depth
  double radius = 0;       // of the sphere about center holding every vertex
  // The area of its first kAreaStep * j triangles (mesh units), for j = 0, 1, ...; and of all.
  // Batches are cut by the area they cover, since a triangle's cost is its pixels.
  static constexpr GLsizei kAreaStep = 16;
  std::vector<double> areaPrefix;
  double area = 0;
  // The area of the first `triangles` triangles, to kAreaStep triangles (exact at the end).
  double areaBefore(GLsizei triangles) const;
};

// shaders/material.glsl's MATERIAL_FEATURES bits beyond the maps (bits 0-6, by MapKind).
enum MaterialFeature : int {
  kFeatureMask = 128,
  kFeatureUnlit = 256,
  kFeatureHeight = 512,
  kFeatureUv1 = 1024,
  kFeatureBlend = 2048,
  kFeatureUvTransform = 4096,
  kFeatureSpecGloss = 8192,
};

// What any of the scene's materials uses (MATERIAL_FEATURES).
int materialFeatures(const Scene& scene);

class GpuScene {
 public:
  // Uploads every mesh and texture. Textures larger than the driver allows are dropped (their
  // materials fall back to colour). Throws Error(kLimitExceeded) when GL runs out of memory.
  GpuScene(const Scene& scene, int maxTextureSize);

  // The texture units draw binds the material maps on: 0 to kMapKinds - 1.
  static constexpr int kMaterialUnits = static_cast<int>(kMapKinds);

  // Draws every instance with `program`, which must use shaders/mesh.vert and material.glsl
  // compiled with this scene's features(). Opaque and MASK materials first, then BLEND ones back
  // to front, blended over them in outputs 0 and 1 (colour, albedo) without writing depth,
  // normals or ids; single-sided materials cull their back faces. `scene` must be the Scene
  // this was built from. When `checkpoint` is set, draws in batches of at most
  // kTrianglesPerBatch triangles that cover at most about `framesPerBatch` frames of pixels,
  // and calls it between them (it may throw to stop the draw: a deadline): 20,000 copies of
  // one face that fills the frame are many batches, not one that runs for seconds. Coverage
  // is bounded from above through `projection`: a triangle's area scaled by its instance's
  // transform (uneven scales fully) and seen face-on at its mesh's nearest depth; since a
  // clipped triangle covers at most one frame, a batch may always hold framesPerBatch
  // triangles. The vertex array, samplers and GL state are restored either way.
  static constexpr GLsizei kTrianglesPerBatch = 256 * 1024;
  void draw(const gl::Program& program, const glm::dmat4& view, const glm::dmat4& projection,
            const Scene& scene, const std::function<void()>& checkpoint = {},
            double framesPerBatch = std::numeric_limits<double>::infinity()) const;

  int features() const { return features_; }

 private:
  const gl::Sampler& sampler(WrapMode u, WrapMode v) const;

  std::vector<GpuMesh> meshes_;
  std::vector<gl::Texture> textures_;  // parallel to scene.textures; empty handle = dropped
  gl::Sampler samplers_[3][3];
  int features_ = 0;
};

}  // namespace atelier
