#include "atelier/gl/renderer.hpp"
#include "atelier/core/sheet.hpp"

#include "atelier/core/clock.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <list>
#include <map>
#include <mutex>
#include <string>

#include "atelier/core/error.hpp"
#include "atelier/core/pass_images.hpp"
#include "environment_textures.hpp"
#include "gl_resources.hpp"
#include "gpu_scene.hpp"
#include "procedural_textures.hpp"
#include "readback.hpp"
#include "render_target.hpp"
#include "style.hpp"

namespace atelier {

namespace {

// The scene framebuffer may take at most this much memory; above it MSAA is reduced, and a
// size that does not fit even without MSAA is refused (kLimitExceeded).
constexpr double kMaxTargetBytes = 2.5 * (1ull << 30);

// Scene targets kept for reuse: up to this many shapes (sizes x attachment sets: compare mode
// alternates styles, the web client previews and full images) within this much memory.
constexpr int kKeptTargets = 3;
constexpr double kKeptTargetBytes = 256.0 * (1 << 20);

// Texture uploads in the middle of a pass happen on this unit (GL 3.3 guarantees 16).
constexpr int kScratchTextureUnit = 15;

// Pass textures one frame may use (every style uses far fewer); with the widest scene target
// this makes the worst-case frame footprint a real bound (frameBytesEstimate).
constexpr int kMaxPassTextures = 8;

// With a deadline, full-screen passes larger than this are drawn in horizontal stripes with a
// deadline check between them: one 2048x2048 watercolor pass takes most of a second here.
constexpr double kStripePixels = 1 << 20;

// With a deadline, scene draws are cut into batches of about this many samples' worth of
// triangles (GpuScene::draw's estimate), with a deadline check between them: llvmpipe shades
// some 150 million a second here, so a batch takes a fraction of a second.
constexpr double kSamplesPerBatch = 32.0 * (1 << 20);

// Bytes per pixel of a frame: the scene target's per sample and resolved, and the passes'.
struct Footprint {
  double perSample = 0, resolved = 0, passes = 0;
};
// The widest scene target (every attachment: colour, albedo, normal + ids, surface; depth) and
// kMaxPassTextures half-float pass textures.
constexpr Footprint kWorstFootprint{4 + 4 * 4, 4 + 4 + 8 + 4, kMaxPassTextures * 8};

// The texture units of one draw or pass, handed out in order from unit 0 (the material
// texture of a scene draw, the first input of a pass), never the scratch unit that texture
// uploads use; unit 0 is left active after every draw.
class TextureUnits {
 public:
  void reset() { next_ = 0; }
  int take() {
    if (next_ >= kScratchTextureUnit)
      throw Error(ErrorCode::kInternal, "a pass binds more than 15 textures");
    return next_++;
  }

 private:
  int next_ = 0;
};

// The scene pass's attachments for a GBufferOutput mask. Normals travel octahedron-encoded
// beside the ids in one RGBA8 attachment and the depth comes from the depth buffer; resolve.frag
// decodes them into half floats. That keeps the multisampled buffers at 12 bytes a sample for
// the line styles (20 when normal + depth had their own RGBA16F attachment and the ids another):
// on the VMs here every fresh MiB costs ~1 ms of page faults in a cold render.
std::vector<Attachment> attachmentsFor(unsigned outputs) {
  const auto on = [&](unsigned bits, GLenum format) { return (outputs & bits) ? format : GL_NONE; };
  std::vector<Attachment> a = {
      {GL_RGBA8, GL_RGBA8},                                          // colour, coverage in alpha
      {on(kGAlbedo, GL_RGBA8), on(kGAlbedo, GL_RGBA8)},              // albedo
      {on(kGNormalDepth, GL_RGBA8), on(kGNormalDepth, GL_RGBA16F)},  // normal + ids -> normal+depth
      {on(kGSurface, GL_RGBA8), on(kGNormalDepth | kGSurface, GL_RGBA8)}};  // N.L, band -> surface
  while (a.size() > 1 && a.back().sampleFormat == GL_NONE && a.back().resolvedFormat == GL_NONE)
    a.pop_back();
  return a;
}

// resolve.frag's RESOLVE_MASK: bit i set when sample attachment i is drawn.
int sampleMask(const std::vector<Attachment>& attachments) {
  int mask = 0;
  for (size_t i = 0; i < attachments.size(); ++i)
    if (attachments[i].sampleFormat != GL_NONE) mask |= 1 << i;
  return mask;
}

struct PooledTexture {
  gl::Texture texture;
  gl::Framebuffer fbo;
  int width, height;
  GLenum format;
  bool busy = false;  // used by the frame in progress
  double bytes() const { return static_cast<double>(width) * height * bytesPerPixel(format); }
};

struct KeptTarget {
  RenderTarget target;
  bool busy = false;  // used by the frame in progress
};

}  // namespace

struct Renderer::Impl {
  GlContext& context;
  std::map<std::string, gl::Program> programs;
  std::map<std::uint64_t, GpuScene> scenes;
  std::list<KeptTarget> targets;                       // most recent first
  std::pair<int, int> size{0, 0}, previousSize{0, 0};  // of this frame and of the last other
  std::list<PooledTexture> pool;
  std::list<std::pair<std::uint64_t, ProceduralSet>> procedural;  // most recent first
  gl::VertexArray emptyVao;
  gl::Framebuffer readFbo;
  // The passes' draw (Frame::drawPassTargets): its framebuffer and depth texture, kept.
  gl::Framebuffer passFbo = gl::makeFramebuffer();
  gl::Texture passDepthTexture;
  std::pair<int, int> passDepthSize{0, 0};
  GLuint passDepth(int w, int h) {
    if (!passDepthTexture || passDepthSize != std::pair{w, h}) {
      passDepthTexture = gl::makeTexture();
      glBindTexture(GL_TEXTURE_2D, passDepthTexture.id());
      glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, w, h, 0, GL_DEPTH_COMPONENT,
                   GL_UNSIGNED_INT, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glBindTexture(GL_TEXTURE_2D, 0);
      passDepthSize = {w, h};
    }
    return passDepthTexture.id();
  }
  std::list<std::pair<std::uint64_t, EnvironmentTextures>> environments;  // most recent first
  gl::Texture brdfLut;
  double frameLimit = 0;  // bytes of targets + pass textures allowed (limitFrameBytes); 0 = none
  bool hitFrameLimit = false;               // the last render stopped at frameLimit
  std::shared_ptr<const Scene> probeScene;  // probeFrameBytes draws this small sphere

  explicit Impl(GlContext& c)
      : context(c), emptyVao(gl::makeVertexArray()), readFbo(gl::makeFramebuffer()) {}

  const gl::Program& program(const std::string& vertex, const gl::ShaderSource& fragment) {
    const std::string key = vertex + "+" + fragment.key();
    auto it = programs.find(key);
    if (it == programs.end()) it = programs.emplace(key, gl::Program(vertex, fragment)).first;
    return it->second;
  }

  const GpuScene& upload(const Scene& scene, RenderTimings& timings) {
    auto it = scenes.find(scene.id);
    if (it != scenes.end()) return it->second;
    const auto start = std::chrono::steady_clock::now();
    auto [pos, inserted] = scenes.try_emplace(scene.id, scene, context.info().maxTextureSize);
    timings.uploadMs = msSince(start);
    return pos->second;
  }

  const ProceduralSet& proceduralFor(std::uint64_t seed) {
    for (auto it = procedural.begin(); it != procedural.end(); ++it)
      if (it->first == seed) {
        procedural.splice(procedural.begin(), procedural, it);
        return procedural.front().second;
      }
    // Uploading binds textures; do it on a scratch unit so the pass's bound inputs survive.
    GLint active = GL_TEXTURE0;
    glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
    glActiveTexture(GL_TEXTURE0 + kScratchTextureUnit);
    procedural.emplace_front(seed, makeProceduralSet(seed));
    glActiveTexture(static_cast<GLenum>(active));
    if (procedural.size() > 4) procedural.pop_back();
    return procedural.front().second;
  }

  // The environment's textures in this context, uploaded on first use (the last 4 kept).
  const EnvironmentTextures& environmentFor(const EnvironmentImage& image, std::uint64_t key) {
    for (auto it = environments.begin(); it != environments.end(); ++it)
      if (it->first == key) {
        environments.splice(environments.begin(), environments, it);
        return environments.front().second;
      }
    GLint active = GL_TEXTURE0;
    glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
    glActiveTexture(GL_TEXTURE0 + kScratchTextureUnit);
    environments.emplace_front(key, uploadEnvironment(*prefilteredFor(image, key)));
    if (!brdfLut) brdfLut = uploadBrdfLut();
    glBindTexture(GL_TEXTURE_2D, 0);
    glBindTexture(GL_TEXTURE_3D, 0);
    glActiveTexture(static_cast<GLenum>(active));
    if (environments.size() > 4) environments.pop_back();
    return environments.front().second;
  }

  // Targets and pass textures held now (kept ones and the frame's).
  double liveBytes() const {
    double bytes = 0;
    for (const KeptTarget& t : targets) bytes += t.target.bytes();
    for (const PooledTexture& p : pool) bytes += p.bytes();
    return bytes;
  }

  // Under a frame limit: frees what the frame in progress does not use until `bytes` more fit,
  // and throws Error(kLimitExceeded) when they still do not.
  void makeRoom(double bytes) {
    if (frameLimit <= 0 || liveBytes() + bytes <= frameLimit) return;
    pool.remove_if([](const PooledTexture& p) { return !p.busy; });
    targets.remove_if([](const KeptTarget& t) { return !t.busy; });
    hitFrameLimit = liveBytes() + bytes > frameLimit;
    if (hitFrameLimit)
      throw Error(ErrorCode::kLimitExceeded,
                  "the render needs more than the " +
                      std::to_string(static_cast<long long>(frameLimit / (1 << 20))) +
                      " MiB of frame memory it may use");
  }

  PooledTexture& acquire(int w, int h, GLenum format) {
    int busy = 0;
    for (PooledTexture& p : pool) {
      if (!p.busy && p.width == w && p.height == h && p.format == format) {
        p.busy = true;
        return p;
      }
      busy += p.busy;
    }
    if (busy >= kMaxPassTextures)
      throw Error(ErrorCode::kInternal,
                  "a style uses more than " + std::to_string(kMaxPassTextures) + " pass textures");
    // Before allocating, drop idle textures of sizes other than this frame's and the previous
    // one's (large ones are hundreds of MB; previews and full images alternate).
    pool.remove_if([&](const PooledTexture& p) {
      const std::pair<int, int> s{p.width, p.height};
      return !p.busy && s != std::pair{w, h} && s != size && s != previousSize;
    });
    makeRoom(static_cast<double>(w) * h * bytesPerPixel(format));
    PooledTexture& p = pool.emplace_back(PooledTexture{gl::makeRenderTexture(format, w, h),
                                                       gl::makeFramebuffer(), w, h, format, true});
    glBindFramebuffer(GL_FRAMEBUFFER, p.fbo.id());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, p.texture.id(), 0);
    gl::checkError("allocating a pass texture");
    return p;
  }

  // The scene target of this shape, reused when one of the last kKeptTargets frames had it (a
  // fresh target costs page faults: ~1 ms per MiB on the VMs here). Others are freed first.
  RenderTarget& targetFor(int w, int h, int samples, const std::vector<Attachment>& attachments) {
    for (auto it = targets.begin(); it != targets.end(); ++it)
      if (it->target.matches(w, h, samples, attachments)) {
        targets.splice(targets.begin(), targets, it);
        targets.front().busy = true;
        return targets.front().target;
      }
    const double needed = RenderTarget::bytesNeeded(w, h, samples, attachments);
    double keptBytes = needed;
    int kept = 1;
    for (auto it = targets.begin(); it != targets.end();) {
      if (it->busy || (kept < kKeptTargets && keptBytes + it->target.bytes() <= kKeptTargetBytes)) {
        keptBytes += it->target.bytes();
        ++kept;
        ++it;
      } else {
        it = targets.erase(it);
      }
    }
    makeRoom(needed);
    targets.push_front(KeptTarget{RenderTarget(w, h, samples, attachments), true});
    return targets.front().target;
  }

  // After a frame: its per-pixel footprint, kept as the style's if larger.
  void measureFootprint(const RenderJob& job) {
    const double pixels = static_cast<double>(job.width) * job.height;
    Footprint f;
    for (const KeptTarget& t : targets)
      if (t.busy) {
        const double resolved = RenderTarget::bytesNeeded(1, 1, 0, t.target.attachments());
        f.resolved += resolved;
        f.perSample += (RenderTarget::bytesNeeded(1, 1, 1, t.target.attachments()) - resolved);
      }
    for (const PooledTexture& p : pool)
      if (p.busy) f.passes += p.bytes() / pixels;
    std::lock_guard lock(footprintsMutex);
    Footprint& kept = footprints[job.style];
    kept.perSample = std::max(kept.perSample, f.perSample);
    kept.resolved = std::max(kept.resolved, f.resolved);
    kept.passes = std::max(kept.passes, f.passes);
    lastFootprint = f;
  }
  Footprint lastFootprint;  // of the last frame

  // The largest footprint measured per style (job.style), shared by every renderer in the
  // process: it is the style code's, whatever the context.
  static inline std::mutex footprintsMutex;
  static inline std::map<std::string, Footprint> footprints;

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

namespace {

// ATELIER_PROFILE=1 prints each pass's time (with a glFinish after it) to stderr.
bool profiling() {
  static const bool on = [] {
    const char* v = std::getenv("ATELIER_PROFILE");
    return v && std::string(v) == "1";
  }();
  return on;
}

class PassTimer {
 public:
  // `shader` must outlive the timer; its name is only built when profiling.
  explicit PassTimer(const gl::ShaderSource& shader)
      : shader_(shader), start_(std::chrono::steady_clock::now()) {
    if (profiling()) glFinish();
  }
  ~PassTimer() {
    if (!profiling()) return;
    glFinish();
    std::fprintf(stderr, "pass %-28s %7.2f ms\n", shader_.key().c_str(), msSince(start_));
  }

 private:
  const gl::ShaderSource& shader_;
  std::chrono::steady_clock::time_point start_;
};

class Frame final : public StyleContext {
 public:
  Frame(Renderer::Impl& r, const RenderJob& job, const Scene& scene, const GpuScene& gpu,
        const View& view, int samples, std::chrono::steady_clock::time_point deadline)
      : StyleContext(job, scene),
        r_(r),
        gpu_(gpu),
        view_(view),
        samples_(samples),
        deadline_(deadline) {}
  ~Frame() override {
    if (fence_) glDeleteSync(fence_);
  }
  Frame(const Frame&) = delete;
  Frame& operator=(const Frame&) = delete;

  // Before a pass: waits for the previous one (at most until the deadline) and throws
  // Error(kTimeout) once the deadline has passed, so a render past it stops at the next pass
  // boundary instead of running on. Without a deadline nothing is waited for.
  void checkDeadline() {
    if (!hasDeadline()) return;
    GLsync previous = fence_;
    fence_ = nullptr;
    waitThenCheck(previous);
  }

  // After a pass's commands: the fence the next checkDeadline waits on.
  void markPassEnd() {
    if (!hasDeadline()) return;
    if (fence_) glDeleteSync(fence_);
    fence_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  }

  // Inside a pass (between draw batches or stripes): fences the commands so far, waits for
  // those before the previous checkpoint (one batch stays in flight while the next is
  // submitted) and throws Error(kTimeout) past the deadline.
  void checkpoint() {
    GLsync previous = fence_;
    fence_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
    waitThenCheck(previous);
  }
  bool hasDeadline() const { return deadline_ != std::chrono::steady_clock::time_point::max(); }
  // The frames of `samples` samples a pixel that one batch of a scene draw may cover.
  double framesPerBatch(int samples) const {
    return kSamplesPerBatch / (static_cast<double>(width()) * height() * samples);
  }

  int samplesUsed() const { return samples_; }
  GLuint presented() const { return presented_; }
  // The first scene draw's colour: its alpha is the beauty's coverage (the mask pass).
  GLuint beautyCoverage() const { return firstColor_; }
  double radius() const { return std::max(scene_.bounds.radius, 1e-300); }

  // The passes' draw (render_passes.hpp): the scene once more at one sample, so that ids and
  // depths are exact, never the mean of two surfaces at an edge, straight into two RGBA8
  // textures that are read back as they are (no resolve pass, no float conversion).
  // Returns them (valid until the frame ends): aov.frag's A and B.
  std::pair<GLuint, GLuint> drawPassTargets() {
    checkDeadline();
    static const gl::ShaderSource kTimerName("aov.frag", {});  // outlives the timer
    PassTimer timer(kTimerName);
    const int w = width(), h = height();
    PooledTexture& a = r_.acquire(w, h, GL_RGBA8);
    PooledTexture& b = r_.acquire(w, h, GL_RGBA8);
    const GLuint depth = r_.passDepth(w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, r_.passFbo.id());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, a.texture.id(), 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, b.texture.id(), 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth, 0);
    const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, buffers);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw Error(ErrorCode::kInternal, "the passes' framebuffer is incomplete");
    glViewport(0, 0, w, h);
    glClearColor(0, 0, 0, 0);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    gl::ShaderSource shader("aov.frag", {});
    shader.defines.emplace_back("MATERIAL_FEATURES", gpu_.features());
    const gl::Program& program = r_.program("mesh.vert", shader);
    glUseProgram(program.id());
    program.set("uProjection", glm::mat4(view_.projection));
    program.set("uOrthographic", job_.camera.orthographic);
    program.setIfUsed("uModelScale", inverseRadius());
    program.set("uDepthRange", glm::vec2(view_.nearPlane, view_.farPlane));
    units_.reset();
    for (int i = 0; i < GpuScene::kMaterialUnits; ++i) units_.take();  // GpuScene::draw's maps
    gpu_.draw(program, view_.view * view_.model, view_.projection, scene_,
              hasDeadline() ? std::function<void()>([this] { checkpoint(); }) : nullptr,
              framesPerBatch(1));
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, 0, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, 0, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, 0, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    gl::checkError("the passes' draw");
    markPassEnd();
    return {a.texture.id(), b.texture.id()};
  }

  GBuffer drawScene(const gl::ShaderSource& fragmentShader, unsigned outputs,
                    const Uniforms& uniforms) override {
    checkDeadline();
    PassTimer timer(fragmentShader);
    outputs |= kGColor;  // coverage lives in the colour's alpha
    const std::vector<Attachment> formats = attachmentsFor(outputs);
    while (samples_ > 1 &&
           RenderTarget::bytesNeeded(width(), height(), samples_, formats) > kMaxTargetBytes)
      samples_ /= 2;
    if (RenderTarget::bytesNeeded(width(), height(), samples_, formats) > kMaxTargetBytes)
      throw Error(ErrorCode::kLimitExceeded,
                  "size " + std::to_string(width()) + "x" + std::to_string(height()) +
                      " needs more framebuffer memory than the " +
                      std::to_string(static_cast<int>(kMaxTargetBytes / (1 << 20))) +
                      " MiB allowed");
    const RenderTarget& target = r_.targetFor(width(), height(), samples_, formats);
    target.bindForDrawing();
    glClearColor(0, 0, 0, 0);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_CULL_FACE);  // many models are open or inconsistently wound
    glDisable(GL_BLEND);

    // The scene's material features compiled in (material.glsl): a scene without normal maps
    // does not pay for them.
    gl::ShaderSource withMaterial = fragmentShader;
    withMaterial.defines.emplace_back("MATERIAL_FEATURES", gpu_.features());
    const gl::Program& program = r_.program("mesh.vert", withMaterial);
    glUseProgram(program.id());
    program.set("uProjection", glm::mat4(view_.projection));
    program.set("uLightDir", glm::vec3(view_.lightDirView));
    program.set("uLightIntensity", job_.light.intensity);
    program.set("uAmbient", job_.light.ambient);
    program.set("uOrthographic", job_.camera.orthographic);
    // Offered to every scene program; those with surface textures (procedural.glsl) use them.
    program.setIfUsed("uGrainScale", height() / 1080.0);
    program.setIfUsed("uModelScale", inverseRadius());
    units_.reset();
    for (int i = 0; i < GpuScene::kMaterialUnits; ++i) units_.take();  // GpuScene::draw's maps
    if (uniforms) uniforms(program);
    gpu_.draw(program, view_.view * view_.model, view_.projection, scene_,
              hasDeadline() ? std::function<void()>([this] { checkpoint(); }) : nullptr,
              framesPerBatch(samples_));
    const gl::Program& resolver = r_.program(
        "fullscreen.vert", gl::ShaderSource("resolve.frag", {{"RESOLVE_MASK", sampleMask(formats)},
                                                             {"RESOLVE_SAMPLES", samples_}}));
    glUseProgram(resolver.id());
    const glm::dmat4& proj = view_.projection;
    resolver.set("uDepthUnproject", glm::vec4(proj[2][2], proj[3][2], proj[2][3], proj[3][3]));
    resolver.set("uDepthScale", inverseRadius());
    target.resolve(resolver, r_.emptyVao.id());
    gl::checkError(fragmentShader.file.c_str());
    markPassEnd();

    GBuffer g;
    const auto tex = [&](size_t i) {
      return i < formats.size() && formats[i].resolvedFormat != GL_NONE ? target.texture(i) : 0u;
    };
    g.color = tex(0);
    if (!firstColor_) firstColor_ = g.color;
    g.albedo = tex(1);
    g.normalDepth = tex(2);
    g.surface = tex(3);
    return g;
  }

  GLuint pass(const gl::ShaderSource& fragmentShader, Inputs inputs, GLenum format,
              const Uniforms& uniforms, int divisor) override {
    checkDeadline();
    PassTimer timer(fragmentShader);
    divisor = std::max(1, divisor);
    const int w = (width() + divisor - 1) / divisor, h = (height() + divisor - 1) / divisor;
    PooledTexture& out = r_.acquire(w, h, format);
    glBindFramebuffer(GL_FRAMEBUFFER, out.fbo.id());
    glViewport(0, 0, w, h);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    const gl::Program& program = r_.program("fullscreen.vert", fragmentShader);
    glUseProgram(program.id());
    units_.reset();
    for (const auto& [name, texture] : inputs) {
      const int unit = units_.take();
      glActiveTexture(GL_TEXTURE0 + unit);
      glBindTexture(GL_TEXTURE_2D, texture);
      program.set(name, unit);
    }
    // What every full-screen pass is offered; each shader declares the ones it uses.
    program.setIfUsed("uTexel", glm::vec2(1.0f / w, 1.0f / h));
    program.setIfUsed("uSize", glm::vec2(w, h));
    program.setIfUsed("uGrainScale", height() / 1080.0);
    setBackground(program);
    if (uniforms) uniforms(program);
    glBindVertexArray(r_.emptyVao.id());
    drawFullscreen(w, h);
    glBindVertexArray(0);
    glActiveTexture(GL_TEXTURE0);
    gl::checkError(fragmentShader.file.c_str());
    markPassEnd();
    return out.texture.id();
  }

  void bindProcedural(const gl::Program& program) override {
    const ProceduralSet& set = r_.proceduralFor(job_.seed);
    const std::pair<const char*, const gl::Texture*> textures[] = {{"uPaper", &set.paper},
                                                                   {"uNoiseLow", &set.noiseLow},
                                                                   {"uNoiseHigh", &set.noiseHigh},
                                                                   {"uHatchA", &set.hatchA},
                                                                   {"uHatchB", &set.hatchB}};
    for (const auto& [name, tex] : textures) {
      const int unit = units_.take();
      glActiveTexture(GL_TEXTURE0 + unit);
      glBindTexture(GL_TEXTURE_2D, tex->id());
      program.set(name, unit);
    }
    glActiveTexture(GL_TEXTURE0);
  }

  void bindEnvironment(const gl::Program& program, const std::string& builtin) override {
    // The built-in environments, made once per process.
    static const EnvironmentImage studio = makeStudioEnvironment();
    static const EnvironmentImage white = makeUniformEnvironment(glm::vec3(1.0f));
    static const std::uint64_t studioKey = environmentKey(studio), whiteKey = environmentKey(white);
    const JobEnvironment& chosen = job_.environment;
    const EnvironmentTextures& env = chosen.image ? r_.environmentFor(*chosen.image, chosen.key)
                                     : builtin == "white" ? r_.environmentFor(white, whiteKey)
                                                          : r_.environmentFor(studio, studioKey);
    const std::pair<const char*, std::pair<GLenum, GLuint>> textures[] = {
        {"uIrradiance", {GL_TEXTURE_2D, env.irradiance.id()}},
        {"uSpecularEnv", {GL_TEXTURE_3D, env.specular.id()}},
        {"uBrdfLut", {GL_TEXTURE_2D, r_.brdfLut.id()}}};
    for (const auto& [name, target] : textures) {
      const int unit = units_.take();
      glActiveTexture(GL_TEXTURE0 + unit);
      glBindTexture(target.first, target.second);
      program.set(name, unit);
    }
    glActiveTexture(GL_TEXTURE0);
    program.set("uSpecularLayers", static_cast<float>(env.layers));
    // View-space directions back to world space: the inverse of the view's rotation.
    const glm::mat3 viewToWorld(glm::transpose(glm::dmat3(view_.view)));
    glUniformMatrix3fv(program.uniform("uViewToWorld"), 1, GL_FALSE, &viewToWorld[0][0]);
  }

  const View& view() const override { return view_; }

  void present(GLuint texture) override { presented_ = texture; }

 private:
  // 1 / bounding radius: model and depth units per radius (uModelScale, uDepthScale).
  double inverseRadius() const { return 1.0 / std::max(scene_.bounds.radius, 1e-300); }

  Renderer::Impl& r_;
  const GpuScene& gpu_;
  const View& view_;
  int samples_;
  TextureUnits units_;  // of the draw or pass in progress
  GLuint presented_ = 0;
  GLuint firstColor_ = 0;
  std::chrono::steady_clock::time_point deadline_;
  GLsync fence_ = nullptr;  // after the last pass, while a deadline is set

  // The full-screen triangle; with a deadline, large passes in stripes with checkpoints.
  void drawFullscreen(int width, int height) {
    const double pixels = static_cast<double>(width) * height;
    if (!hasDeadline() || pixels <= kStripePixels) {
      glDrawArrays(GL_TRIANGLES, 0, 3);
      return;
    }
    struct NoScissor {
      ~NoScissor() { glDisable(GL_SCISSOR_TEST); }
    } noScissor;
    glEnable(GL_SCISSOR_TEST);
    const int rows = std::max(1, static_cast<int>(kStripePixels / width));
    for (int y = 0; y < height; y += rows) {
      if (y > 0) checkpoint();
      glScissor(0, y, width, rows);
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }
  }

  // Waits for `fence` (if any) at most until the deadline and deletes it; throws
  // Error(kTimeout) once the deadline has passed.
  void waitThenCheck(GLsync fence) const {
    if (fence) {
      const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(
          deadline_ - std::chrono::steady_clock::now());
      const GLenum waited =
          glClientWaitSync(fence, GL_SYNC_FLUSH_COMMANDS_BIT,
                           static_cast<GLuint64>(std::max<long long>(0, left.count())));
      glDeleteSync(fence);
      if (waited == GL_TIMEOUT_EXPIRED) throwPastDeadline();
    }
    if (std::chrono::steady_clock::now() > deadline_) throwPastDeadline();
  }

  [[noreturn]] static void throwPastDeadline() {
    throw Error(ErrorCode::kTimeout, "the render passed its deadline and was stopped");
  }
};

}  // namespace

// Reads texture `texture` (width x height, RGBA of `type`) through `fbo` into `out`, bottom
// row first.
static void readTexture(GLuint fbo, GLuint texture, int width, int height, GLenum type, void* out) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, type, out);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, 0, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

// The job's passes, after its beauty is read back: the beauty's coverage first (the passes'
// draw may reuse its target), then one single-sample draw, read back and assembled.
static std::vector<PassImage> renderPasses(GLuint fbo, Frame& frame, const RenderJob& job,
                                           const View& view, const Scene& scene,
                                           RenderTimings& timings) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t pixels = static_cast<std::size_t>(job.width) * job.height;
  // Left uninitialised (new[] without ()): glReadPixels writes every byte, and zeroing three
  // read backs first is a measurable part of cheap renders' passes.
  const auto readBuffer = [&] {
    return std::unique_ptr<std::uint8_t[]>(new std::uint8_t[pixels * 4]);
  };
  std::unique_ptr<std::uint8_t[]> beautyCover, a, b;
  if (job.passes & kPassMask) {
    beautyCover = readBuffer();
    readTexture(fbo, frame.beautyCoverage(), job.width, job.height, GL_UNSIGNED_BYTE,
                beautyCover.get());
  }
  if (job.passes & ~unsigned{kPassMask}) {  // the mask alone needs no draw of its own
    const auto [ta, tb] = frame.drawPassTargets();
    a = readBuffer();
    b = readBuffer();
    readTexture(fbo, ta, job.width, job.height, GL_UNSIGNED_BYTE, a.get());
    readTexture(fbo, tb, job.width, job.height, GL_UNSIGNED_BYTE, b.get());
  }
  gl::checkError("reading the passes back");
  PassBuffers buffers;
  buffers.width = job.width;
  buffers.height = job.height;
  buffers.normalCover = a.get();
  buffers.depthIds = b.get();
  buffers.beautyCover = beautyCover.get();
  buffers.nearPlane = view.nearPlane;
  buffers.farPlane = view.farPlane;
  std::vector<PassImage> passes = assemblePasses(job.passes, buffers, scene);
  timings.passesMs = msSince(start);
  return passes;
}

void setNumbers(const gl::Program& program, const ParamSet& params,
                std::initializer_list<std::pair<const char*, const char*>> uniformsToParams) {
  for (const auto& [uniform, param] : uniformsToParams) program.set(uniform, params.number(param));
}

double StyleContext::scaledPixels(double atReference, double minimum) const {
  return std::max(minimum, atReference * height() / 1080.0);
}

void StyleContext::setBackground(const gl::Program& program) const {
  const Background& bg = job_.background;
  program.setIfUsed("uBackground", glm::vec4(bg.color, bg.transparent ? 0.0f : 1.0f));
}

Renderer::Renderer(GlContext& context) : impl_(std::make_unique<Impl>(context)) {}
Renderer::~Renderer() = default;

void Renderer::forget(std::uint64_t sceneId) {
  impl_->scenes.erase(sceneId);
}

std::size_t Renderer::retainedBytes() const {
  return static_cast<std::size_t>(impl_->liveBytes());
}

void Renderer::releaseRetained(std::size_t keepBytes) {
  // Pass textures first (oldest first), then targets (least recently used first).
  while (impl_->liveBytes() > static_cast<double>(keepBytes) && !impl_->pool.empty())
    impl_->pool.pop_front();
  while (impl_->liveBytes() > static_cast<double>(keepBytes) && !impl_->targets.empty())
    impl_->targets.pop_back();
}

namespace {

std::size_t frameBytes(const Footprint& f, const RenderJob& job, int maxSamples) {
  const int samples = std::clamp(job.samples, 1, std::max(1, maxSamples));
  return static_cast<std::size_t>(static_cast<double>(job.width) * job.height *
                                  (f.perSample * samples + f.resolved + f.passes));
}

}  // namespace

std::size_t Renderer::frameBytesEstimate(const RenderJob& job) const {
  std::lock_guard lock(Impl::footprintsMutex);
  const auto known = Impl::footprints.find(job.style);
  return frameBytes(known != Impl::footprints.end() ? known->second : kWorstFootprint, job,
                    impl_->context.info().maxSamples);
}

bool Renderer::hasFootprint(const std::string& style) const {
  std::lock_guard lock(Impl::footprintsMutex);
  return Impl::footprints.count(style) > 0;
}

std::size_t Renderer::frameBytesWorstCase(const RenderJob& job) const {
  return frameBytes(kWorstFootprint, job, impl_->context.info().maxSamples);
}

std::size_t Renderer::probeFrameBytes(const RenderJob& job) {
  if (!impl_->probeScene) impl_->probeScene = makeSphereScene(6, 12);
  RenderJob probe = job;
  probe.width = probe.height = 16;
  render(*impl_->probeScene, probe);
  // Textures of a fraction of the size round up: a pixel of margin per side and pass.
  Footprint f = impl_->lastFootprint;
  f.passes *= 1.0 + 2.0 / 16;
  return frameBytes(f, job, impl_->context.info().maxSamples);
}

bool Renderer::lastRenderHitFrameLimit() const {
  return impl_->hitFrameLimit;
}

void Renderer::limitFrameBytes(std::size_t bytes) {
  impl_->frameLimit = static_cast<double>(bytes);
}

RenderResult Renderer::render(const Scene& scene, const RenderJob& job,
                              std::chrono::steady_clock::time_point deadline) {
  impl_->hitFrameLimit = false;
  validateJob(job);
  const ResolvedStyle style = resolveStyle(job.style, job.params);
  impl_->checkSize(job);

  RenderResult result;
  const GpuScene& gpu = impl_->upload(scene, result.timings);
  const int samples = std::clamp(job.samples, 1, std::max(1, impl_->context.info().maxSamples));
  const View view =
      computeView(job.camera, job.light, scene, static_cast<double>(job.width) / job.height,
                  upAxisRotation(job.upAxis));

  const auto drawStart = std::chrono::steady_clock::now();
  for (PooledTexture& p : impl_->pool) p.busy = false;
  for (KeptTarget& t : impl_->targets) t.busy = false;
  if (impl_->size != std::pair{job.width, job.height}) {
    impl_->previousSize = impl_->size;
    impl_->size = {job.width, job.height};
  }
  Frame frame(*impl_, job, scene, gpu, view, samples, deadline);
  findStyle(style.style)->render(frame, style.params);
  if (!frame.presented())
    throw Error(ErrorCode::kInternal, "style '" + style.style + "' presented no image");
  frame.checkDeadline();  // the last pass too, before the read back waits for all of it
  glFinish();
  impl_->measureFootprint(job);
  result.timings.drawMs = msSince(drawStart);
  result.samplesUsed = frame.samplesUsed();

  const auto readStart = std::chrono::steady_clock::now();
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->readFbo.id());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, frame.presented(), 0);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  result.image = readBack(job.width, job.height, job.background);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, 0, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::checkError("reading back");
  result.timings.readbackMs = msSince(readStart);
  if (job.passes)
    result.passes = renderPasses(impl_->readFbo.id(), frame, job, view, scene, result.timings);
  return result;
}

RenderResult Renderer::renderSheet(const Scene& scene, const RenderJob& job,
                                   const std::vector<std::string>& styles, int columns,
                                   std::chrono::steady_clock::time_point deadline) {
  RenderResult sheet;
  std::vector<SheetCell> cells;
  for (const std::string& style : styles) {
    RenderJob cell = job;
    cell.style = style;
    cell.params.clear();
    RenderResult r = render(scene, cell, deadline);
    sheet.timings.uploadMs += r.timings.uploadMs;
    sheet.timings.drawMs += r.timings.drawMs;
    sheet.timings.readbackMs += r.timings.readbackMs;
    sheet.samplesUsed = r.samplesUsed;
    cells.push_back({style, std::move(r.image)});
  }
  sheet.image = composeSheet(cells, columns, job.background);
  return sheet;
}

}  // namespace atelier
