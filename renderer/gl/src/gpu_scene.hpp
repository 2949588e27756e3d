#pragma once
// A Scene's meshes and textures uploaded to one GL context.
#include <functional>
#include <vector>

#include "atelier/core/scene.hpp"
#include "gl_resources.hpp"

namespace atelier {

struct GpuMesh {
  gl::VertexArray vao;
  gl::Buffer vertices;
  gl::Buffer indices;
  GLsizei indexCount = 0;
};

class GpuScene {
 public:
  // Uploads every mesh and texture. Textures larger than the driver allows are dropped (their
  // materials fall back to colour). Throws Error(kLimitExceeded) when GL runs out of memory.
  GpuScene(const Scene& scene, int maxTextureSize);

  // Draws every instance with `program`, which must use shaders/mesh.vert and material.glsl.
  // `scene` must be the Scene this was built from. When `checkpoint` is set, draws in batches
  // of at most kTrianglesPerBatch triangles and calls it between them (it may throw to stop
  // the draw: a deadline); the vertex array and sampler are unbound either way.
  static constexpr GLsizei kTrianglesPerBatch = 256 * 1024;
  void draw(const gl::Program& program, const glm::dmat4& view, const Scene& scene,
            const std::function<void()>& checkpoint = {}) const;

 private:
  const gl::Sampler& sampler(WrapMode u, WrapMode v) const;

  std::vector<GpuMesh> meshes_;
  std::vector<gl::Texture> textures_;  // parallel to scene.textures; empty handle = dropped
  gl::Sampler samplers_[3][3];
};

}  // namespace atelier
