// In-process renderer benchmark (Google Benchmark). One GL context for the process; each case
// renders the same job repeatedly (warm: programs compiled, scene uploaded) and reports draw
// (all passes, GPU finished), readback and PNG encode separately as counters in ms.
//
//   build/bench/atelier_render_bench [--benchmark_filter=cel/.*/1024]
//
// Models: samples/knot.obj (11.5k triangles), WusonOBJ.obj and 2CylinderEngine.glb from
// assimp-testmodels when installed, and a generated 1M-triangle sphere (makeSphereScene).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <tuple>

#include "atelier/core/environment.hpp"
#include "atelier/core/styles.hpp"
#include "atelier/gl/gl_context.hpp"
#include "atelier/gl/renderer.hpp"
#include "atelier/import/scene_import.hpp"
#include "atelier/media/png.hpp"

namespace {

using namespace atelier;

struct Shared {
  std::unique_ptr<GlContext> context = GlContext::create();
  std::unique_ptr<Renderer> renderer = std::make_unique<Renderer>(*context);
  std::map<std::string, std::shared_ptr<const Scene>> scenes;
};

Shared& shared() {
  static Shared s;
  return s;
}

std::filesystem::path modelPath(const std::string& name) {
  if (name == "knot") return std::filesystem::path(ATELIER_SOURCE_DIR) / "samples/knot.obj";
  if (name == "wuson") return "/usr/share/assimp/models/OBJ/WusonOBJ.obj";
  return "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
}

// One job rendered repeatedly; with `encode` false it is the limit: draw + read back only.
void renderCase(benchmark::State& state, const std::string& style, const std::string& model,
                int width, int height, bool encode) {
  Shared& s = shared();
  auto& scene = s.scenes[model];
  if (!scene && model == "sphere1m") scene = makeSphereScene(501, 1000);  // 1.0M triangles
  if (!scene) {
    const auto path = modelPath(model);
    if (!std::filesystem::exists(path)) {
      state.SkipWithError(("missing " + path.string()).c_str());
      return;
    }
    scene = loadScene(path);
  }
  RenderJob job;
  job.style = style;
  job.width = width;
  job.height = height;
  s.renderer->render(*scene, job);  // warm: compile, upload, allocate
  double draw = 0, readback = 0, encodeMs = 0;
  for (auto _ : state) {
    const RenderResult r = s.renderer->render(*scene, job);
    if (encode) {
      const auto t = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(encodePng(r.image));
      encodeMs +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    }
    draw += r.timings.drawMs;
    readback += r.timings.readbackMs;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["draw_ms"] = draw / n;
  state.counters["readback_ms"] = readback / n;
  state.counters["encode_ms"] = encodeMs / n;
  state.counters["triangles"] = static_cast<double>(scene->stats.triangles);
}

void add(const std::string& name, const std::string& style, const std::string& model, int width,
         int height, bool encode) {
  benchmark::RegisterBenchmark(
      name.c_str(),
      [=](benchmark::State& st) { renderCase(st, style, model, width, height, encode); })
      ->Unit(benchmark::kMillisecond)
      ->MinTime(0.3);
}

// Image-based lighting's CPU work: the built-in studio made and prefiltered (at start-up, once
// per process), and a new environment at decodeEnvironment's largest size (1024 x 512)
// prefiltered (the first render that names it); the BRDF table (once per process).
void registerEnvironment() {
  benchmark::RegisterBenchmark("environment/studio_make_and_prefilter", [](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(prefilterEnvironment(makeStudioEnvironment()));
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("environment/prefilter_1024x512", [](benchmark::State& st) {
    const EnvironmentImage big = resampleEnvironment(makeStudioEnvironment(), 1024, 512);
    for (auto _ : st) benchmark::DoNotOptimize(prefilterEnvironment(big));
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("environment/brdf_lut", [](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(makeBrdfLut(64));
  })->Unit(benchmark::kMillisecond);
}

void registerAll() {
  registerEnvironment();
  // The jobs behind the end-to-end figures (server load: cel Wuson 512x512; peers: cel and
  // phong Wuson 800x600), in process with encoding, and as the limit: a bare loop that only
  // draws and reads back (no encode, no HTTP). bench/report.py divides by the limit.
  for (const auto& [style, w, h] :
       {std::tuple{"cel", 512, 512}, std::tuple{"cel", 800, 600}, std::tuple{"phong", 800, 600}}) {
    const std::string job =
        std::string(style) + "/wuson/" + std::to_string(w) + "x" + std::to_string(h);
    add(job, style, "wuson", w, h, true);
    add("limit/" + job, style, "wuson", w, h, false);
  }
  for (const StyleInfo& info : styleCatalogue())
    for (const char* model : {"knot", "wuson", "engine", "sphere1m"})
      for (int size : {512, 1024, 2048})
        add(info.name + "/" + model + "/" + std::to_string(size), info.name, model, size, size,
            true);
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
