// `atelier info MODEL` (what the importer sees) and `atelier info --gl` (the GL driver).
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "atelier/core/scene_json.hpp"

#include "atelier/core/animation_summary.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/gl/gl_context.hpp"
#include "atelier/import/scene_import.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "quiet_stderr.hpp"

namespace atelier::cli {

namespace {

struct InfoOptions {
  std::string model;
  bool gl = false;
  bool json = false;
  int gpu = -1;
};

nlohmann::json glJson(const GlInfo& g) {
  return {{"platform", g.platform},
          {"egl_version", g.eglVersion},
          {"vendor", g.vendor},
          {"renderer", g.renderer},
          {"version", g.version},
          {"glsl_version", g.glslVersion},
          {"max_samples", g.maxSamples},
          {"max_texture_size", g.maxTextureSize},
          {"max_renderbuffer_size", g.maxRenderbufferSize},
          {"max_viewport", {g.maxViewportWidth, g.maxViewportHeight}}};
}

// The library's description, plus where this machine found the file and its textures.
nlohmann::json sceneJson(const Scene& s) {
  nlohmann::json d = describeScene(s);
  d["file"] = s.source.string();
  for (std::size_t i = 0; i < s.textureReports.size(); ++i)
    d["textures"]["list"][i]["resolved"] = s.textureReports[i].resolved;
  return d;
}

void printGl(const GlInfo& g) {
  std::printf(
      "platform:  %s (EGL %s)\nvendor:    %s\nrenderer:  %s\nversion:   %s\nGLSL:      %s\n"
      "limits:    max samples %d, max texture %d, max renderbuffer %d, max viewport %dx%d\n",
      g.platform.c_str(), g.eglVersion.c_str(), g.vendor.c_str(), g.renderer.c_str(),
      g.version.c_str(), g.glslVersion.c_str(), g.maxSamples, g.maxTextureSize,
      g.maxRenderbufferSize, g.maxViewportWidth, g.maxViewportHeight);
  std::printf("software:  %s\n",
              g.software ? "yes (a CPU rasteriser: serve --require-gpu refuses it)" : "no (a GPU)");
}

void printScene(const Scene& s) {
  const Bounds& b = s.bounds;
  size_t found = 0;
  for (const TextureReport& t : s.textureReports) found += t.found;
  std::printf(
      "file:       %s\nformat:     %s\nmeshes:     %zu (%zu instances)\ntriangles:  %zu"
      " (%zu points, lines or degenerate faces skipped)\nmaterials:  %zu\n",
      s.source.c_str(), s.stats.format.c_str(), s.stats.meshes, s.stats.instances,
      s.stats.triangles, s.stats.skippedPrimitives, s.materials.size());
  for (const Material& m : s.materials) {
    const nlohmann::json d = describeMaterial(m);
    std::string maps;
    for (const auto& name : d["maps"]) maps += (maps.empty() ? "" : ", ") + name.get<std::string>();
    // A file's names reach the terminal printable only (no escape sequences).
    const std::string name = printableName(m.name);
    std::printf("  %s: %s, %s%s%s, maps: %s\n", name.empty() ? "(unnamed)" : name.c_str(),
                d["model"].get<std::string>().c_str(), d["alpha_mode"].get<std::string>().c_str(),
                m.unlit ? ", unlit" : "", m.doubleSided ? "" : ", single-sided",
                maps.empty() ? "none" : maps.c_str());
  }
  std::printf("textures:   %zu found, %zu missing\n", found, s.textureReports.size() - found);
  for (const TextureReport& t : s.textureReports)
    std::printf(
        "  %-7s %s%s%s\n", t.found ? "found" : "MISSING", printableName(t.reference, 4096).c_str(),
        t.found && t.resolved != t.reference ? " -> " : "",
        t.found && t.resolved != t.reference ? printableName(t.resolved, 4096).c_str() : "");
  const AnimationSummary& a = s.animation;
  std::printf("animations: %zu%s", a.clips.size() + static_cast<std::size_t>(a.unlistedClips),
              a.clips.empty() ? "" : " (rendered in the rest pose)");
  std::printf("\n");
  for (const AnimationClip& c : a.clips)
    std::printf("  %s: %.3f s, %llu channels, %llu morph channels, %llu keys\n",
                c.name.empty() ? "(unnamed)" : c.name.c_str(), c.durationSeconds,
                static_cast<unsigned long long>(c.channels),
                static_cast<unsigned long long>(c.morphChannels),
                static_cast<unsigned long long>(c.keys));
  std::printf("skins:      %llu meshes, %llu joints\nmorphs:     %llu targets\n",
              static_cast<unsigned long long>(a.skinnedMeshes),
              static_cast<unsigned long long>(a.joints),
              static_cast<unsigned long long>(a.morphTargets));
  std::printf(
      "bounds:     min (%g, %g, %g) max (%g, %g, %g)\nsphere:     centre (%g, %g, %g) radius %g\n",
      b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z, b.center.x, b.center.y, b.center.z,
      b.radius);
  for (const std::string& w : s.warnings)
    std::printf("warning:    %s\n", printableName(w, 4096).c_str());
}

int run(const InfoOptions& o) {
  if (o.gl == !o.model.empty())
    throw Error(ErrorCode::kInvalidArgument, "info needs either a MODEL or --gl");
  if (o.gl) {
    GlContextOptions options;
    if (o.gpu >= 0) options.device = o.gpu;
    auto context = GlContext::create(options);
    if (o.json)
      std::puts(glJson(context->info()).dump(2).c_str());
    else
      printGl(context->info());
    return kExitOk;
  }
  std::shared_ptr<const Scene> scene;
  {
    QuietStderr quiet;
    scene = loadScene(o.model);
  }
  if (o.json)
    // Names and references are the file's bytes: never let one of them end the program.
    std::puts(
        sceneJson(*scene).dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  else
    printScene(*scene);
  return kExitOk;
}

}  // namespace

Run addInfoCommand(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "Describe a model, or the OpenGL driver with --gl");
  cmd->add_option("model", o->model, "Model file");
  cmd->add_flag("--gl", o->gl, "Report the EGL platform, GL vendor, renderer, version and limits");
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_option("--gpu", o->gpu, "EGL device index for --gl");
  return [o] { return run(*o); };
}

}  // namespace atelier::cli
