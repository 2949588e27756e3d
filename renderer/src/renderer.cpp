#include "atelier/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "atelier/error.hpp"
#include "gl_resources.hpp"
#include "gpu_scene.hpp"
#include "readback.hpp"
#include "render_target.hpp"

namespace atelier {

namespace {

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

struct Renderer::Impl {
  GlContext& context;
  gl::Program phong;
  std::map<std::uint64_t, GpuScene> scenes;
  std::optional<RenderTarget> target;

  explicit Impl(GlContext& c) : context(c), phong("mesh.vert", "phong.frag") {}

  const GpuScene& upload(const Scene& scene, RenderTimings& timings) {
    auto it = scenes.find(scene.id);
    if (it != scenes.end()) return it->second;
    const auto start = std::chrono::steady_clock::now();
    auto [pos, inserted] = scenes.try_emplace(scene.id, scene, context.info().maxTextureSize);
    timings.uploadMs = msSince(start);
    return pos->second;
  }

  void checkSize(const RenderJob& job) const {
    const GlInfo& info = context.info();
    const int maxW =
        std::min({info.maxRenderbufferSize, info.maxTextureSize, info.maxViewportWidth});
    const int maxH =
        std::min({info.maxRenderbufferSize, info.maxTextureSize, info.maxViewportHeight});
    if (job.width > maxW || job.height > maxH)
      throw Error(ErrorCode::kLimitExceeded, "size " + std::to_string(job.width) + "x" +
                                                 std::to_string(job.height) +
                                                 " exceeds this GL driver's limit of " +
                                                 std::to_string(maxW) + "x" + std::to_string(maxH));
  }
};

Renderer::Renderer(GlContext& context) : impl_(std::make_unique<Impl>(context)) {}
Renderer::~Renderer() = default;

void Renderer::forget(std::uint64_t sceneId) {
  impl_->scenes.erase(sceneId);
}

RenderResult Renderer::render(const Scene& scene, const RenderJob& job) {
  validateJob(job);
  if (job.style != "phong")
    throw Error(ErrorCode::kInvalidArgument,
                "unknown style '" + job.style + "' (available: phong)");
  impl_->checkSize(job);

  RenderResult result;
  const GpuScene& gpu = impl_->upload(scene, result.timings);
  result.samplesUsed = std::clamp(job.samples, 1, std::max(1, impl_->context.info().maxSamples));

  const auto drawStart = std::chrono::steady_clock::now();
  if (!impl_->target || !impl_->target->matches(job.width, job.height, result.samplesUsed)) {
    impl_->target.reset();  // free the old one first: large targets are hundreds of MB
    impl_->target.emplace(job.width, job.height, result.samplesUsed);
  }
  const View view =
      computeView(job.camera, job.light, scene.bounds, static_cast<double>(job.width) / job.height);

  impl_->target->bindForDrawing();
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);  // many models are open or inconsistently wound
  glDisable(GL_BLEND);

  const gl::Program& program = impl_->phong;
  glUseProgram(program.id());
  glUniformMatrix4fv(program.uniform("uProjection"), 1, GL_FALSE,
                     glm::value_ptr(glm::mat4(view.projection)));
  glUniform3fv(program.uniform("uLightDir"), 1, glm::value_ptr(glm::vec3(view.lightDirView)));
  glUniform1f(program.uniform("uLightIntensity"), static_cast<float>(job.light.intensity));
  glUniform1f(program.uniform("uAmbient"), static_cast<float>(job.light.ambient));
  glUniform1i(program.uniform("uOrthographic"), job.camera.orthographic);
  gpu.draw(program, view.view);
  impl_->target->resolve();
  gl::checkError("drawing");
  glFinish();
  result.timings.drawMs = msSince(drawStart);

  const auto readStart = std::chrono::steady_clock::now();
  result.image = readBack(job.width, job.height, job.background);
  gl::checkError("reading back");
  result.timings.readbackMs = msSince(readStart);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return result;
}

}  // namespace atelier
