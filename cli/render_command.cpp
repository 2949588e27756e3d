// `atelier render MODEL -o OUT.png ...`: one job from flags, one image (PNG, WebP, JPEG) written
// atomically or to stdout.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "atelier/core/camera.hpp"
#include "atelier/core/clock.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/param_json.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/core/styles.hpp"
#include "atelier/gl/gl_context.hpp"
#include "atelier/gl/renderer.hpp"
#include "atelier/import/scene_import.hpp"
#include "atelier/importers/importer_pool.hpp"
#include "atelier/media/image_format.hpp"
#include "atelier/media/png.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "job_flags.hpp"
#include "quiet_stderr.hpp"
#include "split_list.hpp"

namespace atelier::cli {

namespace {

struct RenderOptions {
  std::string model;
  std::string output;
  JobFlags flags;
  int gpu = -1;
  int pngLevel = PngOptions{}.compressionLevel;
  std::string format;  // empty: from the output's extension (PNG for stdout)
  int quality = -1;
  bool timings = false;
  bool quiet = false;
  bool isolate = false;         // import in a sandboxed process, as the server does
  int importTimeoutMs = 10000;  // with --isolate
  bool sheet = false;
  std::string sheetStyles;  // comma-separated; empty = every style and preset
  int columns = 0;
};

// The styles a sheet shows: the --styles list, or every style and preset.
std::vector<std::string> sheetStyleNames(const RenderOptions& o) {
  if (!o.sheetStyles.empty()) return splitList(o.sheetStyles, ',');
  return styleAndPresetNames();
}

// The output's format and encoder settings: --format, else the extension (an unknown one is a
// usage error), PNG on stdout.
EncodeOptions buildEncoding(const RenderOptions& o, const RenderJob& job) {
  EncodeOptions e;
  const bool toStdout = o.output == "-";
  if (!o.format.empty()) {
    e.format = imageFormatNamed(o.format, "format");
    if (!toStdout && std::filesystem::path(o.output).has_extension() &&
        imageFormatOfPath(o.output) != e.format)
      throw Error(ErrorCode::kInvalidArgument,
                  o.output + ": the extension does not match --format " + o.format, "output");
  } else if (!toStdout) {
    e.format = imageFormatOfPath(o.output);
  }
  e.quality = o.quality;
  e.png = {o.pngLevel};
  e.matte = matteOf(job.background);
  validateEncodeOptions(e);
  return e;
}

// Writes all bytes to standard output; Error(kIo) when it is closed or full.
void writeStdout(const std::vector<std::uint8_t>& bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(STDOUT_FILENO, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw Error(ErrorCode::kIo, std::string("cannot write the image to stdout: ") +
                                      std::strerror(n < 0 ? errno : EPIPE));
    done += static_cast<std::size_t>(n);
  }
}

// Flags to job: everything that can be checked before touching the model or GL.
RenderJob buildJob(const RenderOptions& o) {
  if (o.pngLevel < 0 || o.pngLevel > 9)
    throw Error(ErrorCode::kInvalidArgument, "png-level must be in [0, 9]");
  RenderJob job = jobFromFlags(o.flags);
  if (o.sheet) {
    for (const std::string& name : sheetStyleNames(o)) resolveStyle(name, {});
  } else {
    resolveStyle(job.style, job.params);  // bad style or parameter: fail before any work
  }
  return job;
}

// The model imported by a sandboxed worker process (engine/importers): what `atelier serve` does
// with strangers' files, for pipelines that render them with the CLI.
std::shared_ptr<const Scene> importIsolated(const RenderOptions& o) {
  engine::ImporterPool pool(engine::ImporterOptions::forTimeout(1, o.importTimeoutMs));
  ImportOptions options;
  options.displayName = o.model;
  const std::filesystem::path file = std::filesystem::absolute(o.model);
  return pool.import(file, file.parent_path(), options);
}

int run(const RenderOptions& o) {
  const RenderJob job = buildJob(o);
  const EncodeOptions encoding = buildEncoding(o, job);
  const auto t0 = std::chrono::steady_clock::now();
  GlContextOptions glOptions;
  if (o.gpu >= 0) glOptions.device = o.gpu;
  // The import (CPU only) and the EGL/GL start-up overlap: each takes tens of milliseconds.
  std::shared_ptr<const Scene> scene;
  std::unique_ptr<GlContext> context;
  double importMs = 0, contextMs = 0;
  {
    QuietStderr quiet;
    std::exception_ptr importError, glError;
    std::thread importer([&] {
      try {
        scene = o.isolate ? importIsolated(o) : loadScene(o.model);
      } catch (...) {
        importError = std::current_exception();
      }
      importMs = msSince(t0);
    });
    try {
      context = GlContext::create(glOptions);
    } catch (...) {
      glError = std::current_exception();
    }
    contextMs = msSince(t0);
    importer.join();
    if (importError) std::rethrow_exception(importError);  // a bad model is reported first
    if (glError) std::rethrow_exception(glError);
  }
  if (!o.quiet)
    for (const std::string& w : scene->warnings)
      std::fprintf(stderr, "atelier: warning: %s: %s\n", o.model.c_str(), w.c_str());
  RenderResult result;
  {
    Renderer renderer(*context);
    result = o.sheet ? renderer.renderSheet(*scene, job, sheetStyleNames(o), o.columns)
                     : renderer.render(*scene, job);
  }
  if (!o.quiet && result.samplesUsed != job.samples)
    std::fprintf(stderr, "atelier: warning: %d samples requested, the driver allows %d\n",
                 job.samples, result.samplesUsed);

  const auto t2 = std::chrono::steady_clock::now();
  const std::vector<std::uint8_t> encoded = encodeImage(result.image, encoding);
  const double encodeMs = msSince(t2);
  if (o.output == "-")
    writeStdout(encoded);
  else
    writeFileAtomic(o.output, encoded);
  // Passes beside the image: NAME.PASS.png.
  const std::filesystem::path out(o.output);
  for (const PassImage& p : result.passes)
    writeFileAtomic(out.parent_path() / (out.stem().string() + "." + passName(p.pass) + ".png"),
                    encodePassPng(p));
  if (o.timings)
    std::fprintf(stderr,
                 "timings: import %.1f ms, context %.1f ms, upload %.1f ms, draw %.1f ms, "
                 "readback %.1f ms, encode %.1f ms, total %.1f ms\n",
                 importMs, contextMs, result.timings.uploadMs, result.timings.drawMs,
                 result.timings.readbackMs, encodeMs, msSince(t0));
  return kExitOk;
}

}  // namespace

Run addRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render a model to an image (PNG, WebP, JPEG)");
  cmd->add_option("model", o->model, "Model file (any format Assimp reads)")->required();
  cmd->add_option("-o,--output", o->output,
                  "Output image: .png, .webp or .jpg (the extension names the format); - for "
                  "stdout")
      ->required();
  cmd->add_option("--format", o->format,
                  "png, webp or jpeg (default: from the output's extension; png on stdout)");
  cmd->add_option("--quality", o->quality,
                  "WebP: 0-100 lossy (default lossless, exact pixels); JPEG: 1-100 (default 90)");
  addJobFlags(cmd, o->flags, "box");
  cmd->add_flag("--sheet", o->sheet,
                "One labelled image with the view in every style (or --styles); --size is per "
                "cell");
  cmd->add_option("--styles", o->sheetStyles, "Comma-separated styles/presets for --sheet");
  cmd->add_option("--columns", o->columns,
                  "Columns of the --sheet grid (default: as square as possible)");
  cmd->add_option("--gpu", o->gpu,
                  "EGL device index (default: ATELIER_EGL_DEVICE, else first GPU, else software)");
  cmd->add_option("--png-level", o->pngLevel, "zlib compression level 0-9 (speed vs size)")
      ->capture_default_str();
  cmd->add_flag("--timings", o->timings, "Print per-stage timings to stderr");
  cmd->add_flag(
      "--isolate", o->isolate,
      "Import the model in a sandboxed process (as the server does): for untrusted files");
  cmd->add_option("--import-timeout", o->importTimeoutMs,
                  "With --isolate: milliseconds before the import is killed")
      ->check(CLI::Range(100, 3600000))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", o->quiet, "No warnings on stderr");
  return [o] { return run(*o); };
}

}  // namespace atelier::cli
