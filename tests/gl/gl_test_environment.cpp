#include "gl_test_environment.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <memory>

#include "atelier/import/scene_import.hpp"
#include "test_paths.hpp"

namespace atelier::test {

namespace {

struct Shared {
  std::unique_ptr<GlContext> context;
  std::unique_ptr<Renderer> renderer;
  std::map<std::string, std::shared_ptr<const Scene>> scenes;
};

Shared& shared() {
  static Shared s;
  if (!s.context) {
    s.context = GlContext::create();
    s.renderer = std::make_unique<Renderer>(*s.context);
  }
  return s;
}

}  // namespace

Renderer& sharedRenderer() {
  return *shared().renderer;
}
const GlInfo& sharedGlInfo() {
  return shared().context->info();
}

RenderResult renderSample(const std::string& model, const RenderJob& job) {
  Shared& s = shared();
  auto& scene = s.scenes[model];
  if (!scene) scene = loadScene(samplePath(model));
  return s.renderer->render(*scene, job);
}

}  // namespace atelier::test

int main(int argc, char** argv) {
  // Every uniform a style sets must be one its shaders declare (gl::strictUniforms): the golden
  // tests render every style and preset, so a misspelt name fails here.
  setenv("ATELIER_STRICT_UNIFORMS", "1", 1);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  // Renderer and context are static: destroyed at exit on this thread, the one that owns them.
  return result;
}
