#include "gpu_scene.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>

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

// The material.glsl sampler of each MapKind (its texture unit is the kind's number).
constexpr const char* kMapSamplers[kMapKinds] = {
    "uBaseTexture",     "uMetalRoughTexture", "uNormalTexture", "uOcclusionTexture",
    "uEmissiveTexture", "uSpecularTexture",   "uOpacityTexture"};

// The material uniforms of one program, looked up once per draw.
struct MaterialLocations {
  explicit MaterialLocations(const gl::Program& p)
      : mapMask(p.uniform("uMapMask")),
        uv1Mask(p.uniform("uUv1Mask")),
        hasTexture(p.uniform("uHasTexture")),
        baseColor(p.uniform("uBaseColor")),
        metallic(p.uniform("uMetallic")),
        roughness(p.uniform("uRoughness")),
        specularColor(p.uniform("uSpecularColor")),
        emissive(p.uniform("uEmissive")),
        normalScale(p.uniform("uNormalScale")),
        occlusionStrength(p.uniform("uOcclusionStrength")),
        alphaCutoff(p.uniform("uAlphaCutoff")),
        alphaMode(p.uniform("uAlphaMode")),
        unlit(p.uniform("uUnlit")),
        heightBump(p.uniform("uHeightBump")),
        specGloss(p.uniform("uSpecGloss")),
        uvTransform(p.uniform("uUvTransform")),
        materialId(p.uniform("uMaterialId")) {}
  GLint mapMask, uv1Mask, hasTexture, baseColor, metallic, roughness, specularColor, emissive,
      normalScale, occlusionStrength, alphaCutoff, alphaMode, unlit, heightBump, specGloss,
      uvTransform, materialId;
};

// KHR_texture_transform's T * R * S on (u, v, 1).
glm::mat3 textureTransform(const TextureSlot& slot) {
  const float c = std::cos(slot.rotation), s = std::sin(slot.rotation);
  const glm::mat3 translation(1, 0, 0, 0, 1, 0, slot.offset.x, slot.offset.y, 1);
  // Columns: u' = cos u + sin v, v' = -sin u + cos v (Khronos TextureTransformTest agrees).
  const glm::mat3 rotation(c, -s, 0, s, c, 0, 0, 0, 1);
  const glm::mat3 scale(slot.scale.x, 0, 0, 0, slot.scale.y, 0, 0, 0, 1);
  return translation * rotation * scale;
}

}  // namespace

int materialFeatures(const Scene& scene) {
  int f = 0;
  for (const Material& m : scene.materials) {
    for (std::size_t k = 0; k < kMapKinds; ++k)
      if (m.maps[k].used()) {
        f |= 1 << k;
        if (m.maps[k].uvSet == 1) f |= kFeatureUv1;
        if (m.maps[k].transformed) f |= kFeatureUvTransform;
      }
    if (m.alphaMode == AlphaMode::kMask) f |= kFeatureMask;
    if (m.alphaMode == AlphaMode::kBlend) f |= kFeatureBlend;
    if (m.unlit) f |= kFeatureUnlit;
    if (m.model == MaterialModel::kSpecularGlossiness) f |= kFeatureSpecGloss;
    if (m.heightBump && m.map(MapKind::kNormal).used()) f |= kFeatureHeight;
  }
  return f;
}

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
    attrib(4, 4, offsetof(Vertex, tangent));
    attrib(5, 2, offsetof(Vertex, uv1));
    gpu.indexCount = static_cast<GLsizei>(mesh.indices.size());
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const Vertex& v : mesh.vertices) {
      lo = glm::min(lo, glm::dvec3(v.position));
      hi = glm::max(hi, glm::dvec3(v.position));
    }
    if (!mesh.vertices.empty()) gpu.center = (lo + hi) * 0.5;
    for (const Vertex& v : mesh.vertices)
      gpu.radius = std::max(gpu.radius, glm::length(glm::dvec3(v.position) - gpu.center));
    gpu.areaPrefix.reserve(mesh.indices.size() / 3 / GpuMesh::kAreaStep + 1);
    for (std::size_t t = 0; 3 * t + 2 < mesh.indices.size(); ++t) {
      if (t % GpuMesh::kAreaStep == 0) gpu.areaPrefix.push_back(gpu.area);
      const glm::dvec3 a(mesh.vertices[mesh.indices[3 * t]].position);
      const glm::dvec3 b(mesh.vertices[mesh.indices[3 * t + 1]].position);
      const glm::dvec3 c(mesh.vertices[mesh.indices[3 * t + 2]].position);
      gpu.area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    if (gpu.areaPrefix.empty()) gpu.areaPrefix.push_back(0.0);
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
      glTexImage2D(GL_TEXTURE_2D, 0, image.srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, image.width,
                   image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
      glGenerateMipmap(GL_TEXTURE_2D);
    }
    textures_.push_back(std::move(tex));
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  gl::checkError("uploading textures");
  features_ = materialFeatures(scene);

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

namespace {

double frobeniusSquared(const glm::dmat3& m) {
  double sum = 0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) sum += m[c][r] * m[c][r];
  return sum;
}

}  // namespace

double GpuMesh::areaBefore(GLsizei triangles) const {
  if (triangles >= indexCount / 3) return area;
  return areaPrefix[static_cast<std::size_t>(triangles / kAreaStep)];
}

const gl::Sampler& GpuScene::sampler(WrapMode u, WrapMode v) const {
  return samplers_[static_cast<int>(u)][static_cast<int>(v)];
}

void GpuScene::draw(const gl::Program& program, const glm::dmat4& view,
                    const glm::dmat4& projection, const Scene& scene,
                    const std::function<void()>& checkpoint, double framesPerBatch) const {
  // A checkpoint may throw: leave no vertex array, sampler or state behind for the next pass.
  struct Restore {
    ~Restore() {
      glBindVertexArray(0);
      for (int unit = kMaterialUnits - 1; unit >= 0; --unit) {
        glActiveTexture(GL_TEXTURE0 + unit);
        glBindSampler(unit, 0);
        glBindTexture(GL_TEXTURE_2D, 0);
      }
      glDisable(GL_BLEND);
      glColorMaski(2, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glColorMaski(3, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glDepthMask(GL_TRUE);
      glDisable(GL_CULL_FACE);
      glFrontFace(GL_CCW);
    }
  } restore;
  const GLint modelView = program.uniform("uModelView");
  const GLint normalMatrix = program.uniform("uNormalMatrix");
  const GLint objectId = program.uniform("uObjectId");
  const MaterialLocations loc(program);
  for (std::size_t k = 0; k < kMapKinds; ++k)
    glUniform1i(program.uniform(kMapSamplers[k]), static_cast<GLint>(k));

  const auto bindMaterial = [&](int index) {
    const Material& m = scene.materials[static_cast<std::size_t>(index)];
    int mapMask = 0, uv1Mask = 0;
    std::array<glm::mat3, kMapKinds> transforms;
    for (std::size_t k = 0; k < kMapKinds; ++k) {
      const TextureSlot& slot = m.maps[k];
      transforms[k] = slot.transformed ? textureTransform(slot) : glm::mat3(1.0f);
      const bool present = slot.used() && textures_[static_cast<std::size_t>(slot.image)];
      if (!present) continue;
      mapMask |= 1 << k;
      if (slot.uvSet == 1) uv1Mask |= 1 << k;
      glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(k));
      glBindTexture(GL_TEXTURE_2D, textures_[static_cast<std::size_t>(slot.image)].id());
      glBindSampler(static_cast<GLuint>(k), sampler(slot.wrapU, slot.wrapV).id());
    }
    glActiveTexture(GL_TEXTURE0);
    glUniform1i(loc.mapMask, mapMask);
    glUniformMatrix3fv(loc.uvTransform, static_cast<GLsizei>(kMapKinds), GL_FALSE,
                       glm::value_ptr(transforms[0]));
    glUniform1i(loc.uv1Mask, uv1Mask);
    glUniform1i(loc.hasTexture, (mapMask & 1) != 0);
    glUniform4fv(loc.baseColor, 1, glm::value_ptr(m.baseColor));
    glUniform1f(loc.metallic, m.metallic);
    glUniform1f(loc.roughness, m.roughness);
    glUniform3fv(loc.specularColor, 1, glm::value_ptr(m.specularColor));
    glUniform3fv(loc.emissive, 1, glm::value_ptr(m.emissive));
    glUniform1f(loc.normalScale, m.normalScale);
    glUniform1f(loc.occlusionStrength, m.occlusionStrength);
    glUniform1f(loc.alphaCutoff, m.alphaCutoff);
    glUniform1i(loc.alphaMode, static_cast<GLint>(m.alphaMode));
    glUniform1i(loc.unlit, m.unlit);
    glUniform1i(loc.heightBump, m.heightBump);
    glUniform1i(loc.specGloss, m.model == MaterialModel::kSpecularGlossiness);
    glUniform1f(loc.materialId, static_cast<float>(index % 255 + 1) / 255.0f);
    if (m.doubleSided)
      glDisable(GL_CULL_FACE);
    else
      glEnable(GL_CULL_FACE);
  };

  // Opaque and MASK instances in file order; BLEND ones after them, farthest first.
  std::vector<std::size_t> opaque;
  std::vector<std::pair<double, std::size_t>> blended;  // view depth (negative z), instance
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& inst = scene.instances[i];
    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)];
    if (scene.materials[static_cast<std::size_t>(mesh.material)].alphaMode != AlphaMode::kBlend) {
      opaque.push_back(i);
      continue;
    }
    const glm::dvec4 c = view * inst.transform *
                         glm::dvec4(meshes_[static_cast<std::size_t>(inst.mesh)].center, 1.0);
    blended.emplace_back(c.z, i);
  }
  std::stable_sort(blended.begin(), blended.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });

  int boundMaterial = -1;
  GLsizei sinceCheckpoint = 0;  // triangles drawn since the last checkpoint
  double framesSince = 0;       // and the frames of pixels they cover
  // Frames of pixels per unit of view-space area facing the camera at depth 1 (perspective) or
  // anywhere (orthographic): the NDC square is 2 x 2.
  const bool orthographic = projection[3][3] == 1.0;
  const double framesPerUnit = std::abs(projection[0][0] * projection[1][1]) / 4.0;
  // The near plane, where a perspective triangle is largest: P[3][2] = -2fn/(f-n), P[2][2] =
  // -(f+n)/(f-n).
  const double nearPlane =
      orthographic ? 1.0 : std::max(std::abs(projection[3][2] / (projection[2][2] - 1.0)), 1e-9);
  // A triangle clipped to the frame covers at most one frame: a batch may always hold this many.
  const auto minBatch = static_cast<GLsizei>(
      std::clamp(std::floor(framesPerBatch), 1.0, static_cast<double>(kTrianglesPerBatch)));
  // The estimate is an upper bound, loose where the camera is inside a mesh's sphere (a room, a
  // close-up): there every batch would be minBatch triangles, thousands of checkpoints. So the
  // budget adapts to what batches really take: doubled while a batch takes under 10 ms,
  // halved (to the estimate at least) when one takes over 40 ms. A batch that truly covers
  // many frames stays small; one whose estimate was pessimistic grows in a few steps. The
  // growth is capped: a model whose cheap triangles come first and whose costly ones follow
  // gets at most kMaxBudgetScale times the estimate in one batch.
  constexpr double kMaxBudgetScale = 64;
  double budgetScale = 1;
  auto lastCheckpoint = std::chrono::steady_clock::now();
  const auto adaptingCheckpoint = [&] {
    checkpoint();
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - lastCheckpoint).count();
    lastCheckpoint = now;
    if (ms < 10)
      budgetScale = std::min(budgetScale * 2, kMaxBudgetScale);
    else if (ms > 40)
      budgetScale = std::max(budgetScale / 2, 1.0);
  };
  const auto drawInstance = [&](std::size_t index) {
    const Instance& inst = scene.instances[index];
    glUniform1f(objectId, static_cast<float>(index % 255 + 1) / 255.0f);
    // view * model in double precision: models far from the origin keep their precision.
    const glm::dmat4 mv = view * inst.transform;
    const glm::dmat3 linear(mv);
    const double det = glm::determinant(linear);
    if (std::abs(det) < 1e-300) return;     // collapsed instance
    glFrontFace(det < 0 ? GL_CW : GL_CCW);  // a mirroring transform turns the winding round
    const glm::mat4 mvf(mv);
    const glm::dmat3 inverse = glm::inverse(linear);
    const glm::mat3 nf(glm::transpose(inverse));
    glUniformMatrix4fv(modelView, 1, GL_FALSE, glm::value_ptr(mvf));
    glUniformMatrix3fv(normalMatrix, 1, GL_FALSE, glm::value_ptr(nf));

    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)];
    if (mesh.material != boundMaterial) {
      bindMaterial(mesh.material);
      boundMaterial = mesh.material;
    }
    const GpuMesh& gpu = meshes_[static_cast<std::size_t>(inst.mesh)];
    glBindVertexArray(gpu.vao.id());
    if (!checkpoint) {
      glDrawElements(GL_TRIANGLES, gpu.indexCount, GL_UNSIGNED_INT, nullptr);
      return;
    }
    // Batches across instances too: many small instances add up like one large mesh. Each
    // ends at kTrianglesPerBatch or at framesPerBatch, whichever comes first (at least one
    // step of kAreaStep triangles, and minBatch, so that every batch draws something).
    // The mesh's area in view space grows by at most |det| * |inverse|_F (the cofactor
    // matrix's norm, which bounds the product of the two largest singular values: uneven
    // scales count fully); a perspective one is largest at the mesh's nearest depth.
    const double areaScale = std::abs(det) * std::sqrt(frobeniusSquared(inverse));
    double depth = 1.0;
    if (!orthographic) {
      const glm::dvec3 c(mv * glm::dvec4(gpu.center, 1.0));
      const double reach = gpu.radius * std::sqrt(frobeniusSquared(linear));
      depth = std::max(-c.z - reach, nearPlane);
    }
    const double framesPerMeshArea = framesPerUnit * areaScale / (depth * depth);
    const GLsizei triangles = gpu.indexCount / 3;
    for (GLsizei first = 0; first < triangles;) {
      GLsizei last = std::min(triangles, first + (kTrianglesPerBatch - sinceCheckpoint));
      const double room = (framesPerBatch * budgetScale - framesSince) / framesPerMeshArea;
      if (std::isfinite(room)) {
        // The last step whose prefix stays within the room left.
        const double limit = gpu.areaBefore(first) + room;
        const auto step = std::upper_bound(gpu.areaPrefix.begin(), gpu.areaPrefix.end(), limit);
        const auto steps = static_cast<GLsizei>(step - gpu.areaPrefix.begin()) - 1;
        const GLsizei byArea =
            gpu.area <= limit ? triangles
                              : std::max({steps * GpuMesh::kAreaStep,
                                          (first / GpuMesh::kAreaStep + 1) * GpuMesh::kAreaStep,
                                          first + static_cast<GLsizei>(std::min(
                                                      minBatch * budgetScale,
                                                      static_cast<double>(kTrianglesPerBatch)))});
        last = std::min(last, byArea);
      }
      glDrawElements(GL_TRIANGLES, 3 * (last - first), GL_UNSIGNED_INT,
                     // GL's API: an index buffer offset passed as a pointer.
                     reinterpret_cast<const void*>(  // NOLINT(performance-no-int-to-ptr)
                         static_cast<std::uintptr_t>(3 * first) * sizeof(GLuint)));
      sinceCheckpoint += last - first;
      framesSince += (gpu.areaBefore(last) - gpu.areaBefore(first)) * framesPerMeshArea;
      first = last;
      if (sinceCheckpoint >= kTrianglesPerBatch || framesSince >= framesPerBatch * budgetScale) {
        adaptingCheckpoint();
        sinceCheckpoint = 0;
        framesSince = 0;
      }
    }
  };
  for (std::size_t i : opaque) drawInstance(i);
  if (blended.empty()) return;
  // Blended over what is drawn: colour and albedo (premultiplied, coverage adding up in
  // alpha); normals, ids, N.L and depth stay those of what is behind, so lines and NPR
  // passes see through glass. No order-independent transparency: instances sort by their
  // centres, and triangles within one draw in their file order.
  glEnablei(GL_BLEND, 0);
  glEnablei(GL_BLEND, 1);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glColorMaski(2, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glColorMaski(3, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glDepthMask(GL_FALSE);
  for (const auto& [depth, i] : blended) drawInstance(i);
}

}  // namespace atelier
