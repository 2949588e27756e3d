#include "gpu_scene.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include <glm/gtc/type_ptr.hpp>

namespace atelier {

namespace {

GLint glWrap(WrapMode m) {
  switch (m) {
    case WrapMode::kMirroredRepeat: return GL_MIRRORED_REPEAT;
    case WrapMode::kClampToEdge: return GL_CLAMP_TO_EDGE;
    default: return GL_REPEAT;
  }
}

}  // namespace

GpuScene::GpuScene(const Scene& scene, int maxTextureSize) {
  for (const Mesh& mesh : scene.meshes) {
    GpuMesh gpu;
    gpu.vao = gl::makeVertexArray();
    gpu.vertices = gl::makeBuffer();
    gpu.indices = gl::makeBuffer();
    glBindVertexArray(gpu.vao.id());
    glBindBuffer(GL_ARRAY_BUFFER, gpu.vertices.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(Vertex)),
                 mesh.vertices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.indices.id());
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                 mesh.indices.data(), GL_STATIC_DRAW);
    const auto attrib = [](GLuint index, GLint size, size_t offset) {
      glEnableVertexAttribArray(index);
      glVertexAttribPointer(
          index, size, GL_FLOAT, GL_FALSE, sizeof(Vertex),
          // GL's API: a buffer offset passed as a pointer.
          reinterpret_cast<const void*>(offset));  // NOLINT(performance-no-int-to-ptr)
    };
    attrib(0, 3, offsetof(Vertex, position));
    attrib(1, 3, offsetof(Vertex, normal));
    attrib(2, 2, offsetof(Vertex, uv));
    attrib(3, 4, offsetof(Vertex, color));
    gpu.indexCount = static_cast<GLsizei>(mesh.indices.size());
    meshes_.push_back(std::move(gpu));
  }
  glBindVertexArray(0);
  gl::checkError("uploading meshes");

  for (const TextureImage& image : scene.textures) {
    gl::Texture tex;
    if (image.width <= maxTextureSize && image.height <= maxTextureSize) {
      tex = gl::makeTexture();
      glBindTexture(GL_TEXTURE_2D, tex.id());
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, image.width, image.height, 0, GL_RGBA,
                   GL_UNSIGNED_BYTE, image.rgba.data());
      glGenerateMipmap(GL_TEXTURE_2D);
    }
    textures_.push_back(std::move(tex));
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  gl::checkError("uploading textures");

  for (int u = 0; u < 3; ++u)
    for (int v = 0; v < 3; ++v) {
      gl::Sampler& s = samplers_[u][v];
      s = gl::makeSampler();
      glSamplerParameteri(s.id(), GL_TEXTURE_WRAP_S, glWrap(static_cast<WrapMode>(u)));
      glSamplerParameteri(s.id(), GL_TEXTURE_WRAP_T, glWrap(static_cast<WrapMode>(v)));
      glSamplerParameteri(s.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
      glSamplerParameteri(s.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
}

const gl::Sampler& GpuScene::sampler(WrapMode u, WrapMode v) const {
  return samplers_[static_cast<int>(u)][static_cast<int>(v)];
}

void GpuScene::draw(const gl::Program& program, const glm::dmat4& view, const Scene& scene,
                    const std::function<void()>& checkpoint) const {
  // A checkpoint may throw: leave no vertex array or sampler bound behind for the next pass.
  struct Unbind {
    ~Unbind() {
      glBindVertexArray(0);
      glBindSampler(0, 0);
    }
  } unbind;
  const GLint modelView = program.uniform("uModelView");
  const GLint normalMatrix = program.uniform("uNormalMatrix");
  const GLint hasTexture = program.uniform("uHasTexture");
  const GLint baseColor = program.uniform("uBaseColor");
  const GLint specularColor = program.uniform("uSpecularColor");
  const GLint shininess = program.uniform("uShininess");
  const GLint objectId = program.uniform("uObjectId");
  const GLint materialId = program.uniform("uMaterialId");
  glUniform1i(program.uniform("uBaseTexture"), 0);
  glActiveTexture(GL_TEXTURE0);

  int boundMaterial = -1;
  int instanceIndex = 0;
  GLsizei sinceCheckpoint = 0;  // triangles drawn since the last checkpoint
  for (const Instance& inst : scene.instances) {
    glUniform1f(objectId, static_cast<float>(instanceIndex++ % 255 + 1) / 255.0f);
    // view * model in double precision: models far from the origin keep their precision.
    const glm::dmat4 mv = view * inst.transform;
    const glm::dmat3 linear(mv);
    if (std::abs(glm::determinant(linear)) < 1e-300) continue;  // collapsed instance
    const glm::mat4 mvf(mv);
    const glm::mat3 nf(glm::transpose(glm::inverse(linear)));
    glUniformMatrix4fv(modelView, 1, GL_FALSE, glm::value_ptr(mvf));
    glUniformMatrix3fv(normalMatrix, 1, GL_FALSE, glm::value_ptr(nf));

    const Mesh& mesh = scene.meshes[inst.mesh];
    if (mesh.material != boundMaterial) {
      const Material& m = scene.materials[mesh.material];
      const bool textured = m.texture >= 0 && textures_[m.texture];
      glUniform1i(hasTexture, textured);
      if (textured) {
        glBindTexture(GL_TEXTURE_2D, textures_[m.texture].id());
        glBindSampler(0, sampler(m.wrapU, m.wrapV).id());
      }
      glUniform4fv(baseColor, 1, glm::value_ptr(m.baseColor));
      glUniform3fv(specularColor, 1, glm::value_ptr(m.specularColor));
      glUniform1f(shininess, m.shininess);
      glUniform1f(materialId, static_cast<float>(mesh.material % 255 + 1) / 255.0f);
      boundMaterial = mesh.material;
    }
    const GpuMesh& gpu = meshes_[inst.mesh];
    glBindVertexArray(gpu.vao.id());
    if (!checkpoint) {
      glDrawElements(GL_TRIANGLES, gpu.indexCount, GL_UNSIGNED_INT, nullptr);
      continue;
    }
    // Batches across instances too: many small instances add up like one large mesh.
    for (GLsizei first = 0; first < gpu.indexCount;) {
      const GLsizei count =
          std::min<GLsizei>(gpu.indexCount - first, 3 * (kTrianglesPerBatch - sinceCheckpoint));
      glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT,
                     // GL's API: an index buffer offset passed as a pointer.
                     reinterpret_cast<const void*>(  // NOLINT(performance-no-int-to-ptr)
                         static_cast<std::uintptr_t>(first) * sizeof(GLuint)));
      first += count;
      sinceCheckpoint += count / 3;
      if (sinceCheckpoint >= kTrianglesPerBatch) {
        checkpoint();
        sinceCheckpoint = 0;
      }
    }
  }
}

}  // namespace atelier
