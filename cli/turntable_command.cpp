// `atelier turntable MODEL -o spin.webp`: the model spins once about its up axis, framed on its
// bounding sphere (it never leaves the frame or changes scale), looping seamlessly.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "atelier/core/clock.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/core/styles.hpp"
#include "atelier/core/turntable.hpp"
#include "atelier/gl/gl_context.hpp"
#include "atelier/gl/renderer.hpp"
#include "atelier/import/scene_import.hpp"
#include "atelier/media/animated_webp.hpp"
#include "atelier/media/image_format.hpp"
#include "atelier/media/png.hpp"
#include "atelier/media/video.hpp"
#include "batch/batch_plan.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "job_flags.hpp"
#include "quiet_stderr.hpp"

namespace atelier::cli {

namespace {

struct TurntableOptions {
  std::string model, output;
  JobFlags flags;
  int frames = 36;
  double seconds = 3;
  double fps = 0;  // 0: frames / seconds
  int quality = -1;
  bool boil = false;
  bool timings = false;
  bool quiet = false;
  int gpu = -1;
};

int run(const TurntableOptions& o) {
  RenderJob job = jobFromFlags(o.flags);
  resolveStyle(job.style, job.params);  // a bad style or parameter fails before any work
  checkTurntableFrames(o.frames);
  if (!(o.seconds > 0) && o.fps <= 0)
    throw Error(ErrorCode::kInvalidArgument, "--seconds must be > 0", "seconds");
  const double fps = o.fps > 0 ? o.fps : o.frames / o.seconds;
  // A template with {frame} writes numbered stills; otherwise the extension names the
  // animation's format.
  const bool stills = o.output.find("{frame") != std::string::npos;
  EncodeOptions still;
  if (stills) {
    still.format = imageFormatOfPath(batch::expandTemplate(o.output, {{"frame", "0"}}));
    still.quality = o.quality;
    still.matte = matteOf(job.background);
    validateEncodeOptions(still);
  } else {
    const std::string ext = std::filesystem::path(o.output).extension().string();
    VideoFormat video;
    if (ext != ".webp" && !videoFormatOfPath(o.output, video))
      throw Error(ErrorCode::kInvalidArgument,
                  o.output +
                      ": turntables are written as .webp (animated), .mp4, .gif or "
                      "numbered stills ('frames/{frame:03}.png'); '" +
                      ext + "' is not supported",
                  "output");
    if (ext == ".mp4" && (job.width % 2 || job.height % 2))
      throw Error(ErrorCode::kInvalidArgument, "MP4 needs an even width and height", "size");
  }
  if (o.quality < -1 || o.quality > 100)
    throw Error(ErrorCode::kInvalidArgument, "--quality must be in [0, 100]", "quality");

  const auto t0 = std::chrono::steady_clock::now();
  std::shared_ptr<const Scene> scene;
  std::unique_ptr<GlContext> context;
  {
    QuietStderr quiet;
    scene = loadScene(o.model);
    GlContextOptions gl;
    if (o.gpu >= 0) gl.device = o.gpu;
    context = GlContext::create(gl);
  }
  if (!o.quiet)
    for (const std::string& w : scene->warnings)
      std::fprintf(stderr, "atelier: warning: %s: %s\n", o.model.c_str(), w.c_str());
  const double setupMs = msSince(t0);

  // Frame i at azimuth + 360 i / N: frame N would be frame 0 again, so the loop is seamless.
  // The same seed every frame keeps paper and strokes still; --boil changes it each frame.
  std::vector<Image> frames;
  double renderMs = 0, encodeMs = 0;
  {
    Renderer renderer(*context);
    for (int i = 0; i < o.frames; ++i) {
      RenderJob frame = job;
      frame.camera.azimuth = turntableAzimuth(job.camera.azimuth, i, o.frames);
      if (o.boil) frame.seed = job.seed + static_cast<std::uint64_t>(i);
      const auto r0 = std::chrono::steady_clock::now();
      Image image = renderer.render(*scene, frame).image;
      renderMs += msSince(r0);
      if (stills) {
        const auto e0 = std::chrono::steady_clock::now();
        const std::vector<std::uint8_t> bytes = encodeImage(image, still);
        encodeMs += msSince(e0);
        const std::filesystem::path path =
            batch::expandTemplate(o.output, {{"frame", std::to_string(i)}});
        if (!path.parent_path().empty()) std::filesystem::create_directories(path.parent_path());
        writeFileAtomic(path, bytes);
      } else {
        frames.push_back(std::move(image));
      }
    }
  }
  VideoFormat video;
  if (!stills && videoFormatOfPath(o.output, video)) {
    const auto e0 = std::chrono::steady_clock::now();
    VideoOptions v;
    v.format = video;
    v.fps = fps;
    v.matte = matteOf(job.background);
    writeVideo(frames, o.output, v);
    encodeMs += msSince(e0);
  } else if (!stills) {
    const auto e0 = std::chrono::steady_clock::now();
    AnimationOptions a;
    a.fps = fps;
    a.quality = o.quality;
    const std::vector<std::uint8_t> bytes = encodeAnimatedWebp(frames, a);
    encodeMs += msSince(e0);
    writeFileAtomic(o.output, bytes);
  }
  if (o.timings)
    std::fprintf(stderr,
                 "timings: setup %.1f ms, %d frames rendered in %.1f ms, encoded in %.1f ms "
                 "(%.0f%% of the total), total %.1f ms\n",
                 setupMs, o.frames, renderMs, encodeMs,
                 100.0 * encodeMs / std::max(1.0, renderMs + encodeMs), msSince(t0));
  return kExitOk;
}

}  // namespace

Run addTurntableCommand(CLI::App& app) {
  auto o = std::make_shared<TurntableOptions>();
  CLI::App* cmd = app.add_subcommand(
      "turntable",
      "Render the model spinning once about its up axis (animated WebP, MP4, GIF or stills)");
  cmd->add_option("model", o->model, "Model file (any format Assimp reads)")->required();
  cmd->add_option("-o,--output", o->output,
                  "spin.webp (animated), spin.mp4 (H.264), spin.gif, or numbered stills: "
                  "'frames/{frame:03}.png'")
      ->required();
  o->flags.size = "512x512";  // before the flags: --help shows it as the default
  addJobFlags(cmd, o->flags, "sphere");
  cmd->add_option("--frames", o->frames, "Frames in one turn")->capture_default_str();
  cmd->add_option("--seconds", o->seconds, "Length of one turn")->capture_default_str();
  cmd->add_option("--fps", o->fps, "Frames per second (instead of --seconds)");
  cmd->add_option("--quality", o->quality,
                  "WebP: 0-100 lossy (default lossless, frames exactly the stills)");
  cmd->add_flag("--boil", o->boil,
                "A new procedural seed every frame: paper and strokes move (default: still)");
  cmd->add_option("--gpu", o->gpu, "EGL device index");
  cmd->add_flag("--timings", o->timings, "Print render and encode times to stderr");
  cmd->add_flag("-q,--quiet", o->quiet, "No warnings on stderr");
  return [o] { return run(*o); };
}

}  // namespace atelier::cli
