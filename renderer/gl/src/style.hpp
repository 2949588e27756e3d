#pragma once
// A style is a technique: it declares its parameters and renders a frame through a
// StyleContext (G-buffer pass, then post passes). Adding a style (docs/ARCHITECTURE.md):
// its shaders in shaders/ (embedded by the glob in renderer/CMakeLists.txt), its schema in
// src/styles/<name>_info.cpp (atelier_core) and its render function in
// src/styles/<name>_style.cpp (atelier_gl), one line in style_registry.cpp; then its
// golden images (the golden test covers every registered style:
// ATELIER_UPDATE_GOLDEN=1 build/tests/atelier_gl_tests, look at them, commit them).
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "atelier/core/render_job.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/core/styles.hpp"
#include "gl_resources.hpp"

namespace atelier {

// G-buffer outputs, written by shaders/gbuffer.glsl (fragment outputs 0-3).
enum GBufferOutput : unsigned {
  kGColor = 1,        // RGBA8: the style's shaded colour (sRGB), alpha = coverage after resolve
  kGAlbedo = 2,       // RGBA8: surface colour (sRGB) before lighting
  kGNormalDepth = 4,  // drawn per sample as an RGBA8 octahedral normal + ids; resolved into
                      // RGBA16F view-space normal + view depth in bounding radii, and the
                      // surface texture's ids (object, material mod 256) in x, y
  kGSurface = 8,      // the surface texture's z, w: N.L and the style's band value
  kGAll = 15,
};

struct GBuffer {
  GLuint color = 0, albedo = 0, normalDepth = 0, surface = 0;
};

struct ProceduralSet;  // GPU textures for one seed (procedural_textures.hpp)

using Uniforms = std::function<void(const gl::Program&)>;
using Inputs = std::initializer_list<std::pair<const char*, GLuint>>;

class StyleContext {
 public:
  virtual ~StyleContext() = default;
  const RenderJob& job() const { return job_; }
  const Scene& scene() const { return scene_; }
  int width() const { return job_.width; }
  int height() const { return job_.height; }

  // A length given in pixels at a 1080-pixel-high reference, scaled to the output height and
  // never below `minimum` pixels (so lines never vanish on small images).
  double scaledPixels(double atReference, double minimum) const;

  // Draws the scene with shaders/mesh.vert + `fragmentShader` (a file, or a file with
  // defines) into the G-buffer outputs in
  // `outputs` (a GBufferOutput mask) and returns the resolved textures. Light, camera and
  // material uniforms are set; `uniforms` sets the style's own.
  virtual GBuffer drawScene(const gl::ShaderSource& fragmentShader, unsigned outputs,
                            const Uniforms& uniforms) = 0;

  // A full-screen pass: shaders/fullscreen.vert + `fragmentShader`, each input texture bound
  // to its sampler uniform, writing a new texture of `format` (GL_RGBA8, GL_RGBA16F, GL_R8) at the
  // output size divided by `divisor` (rounded up: one texel per divisor x divisor block).
  // uTexel (1/size) and uSize are the pass's own. Returns the texture, valid until the frame
  // ends.
  virtual GLuint pass(const gl::ShaderSource& fragmentShader, Inputs inputs, GLenum format,
                      const Uniforms& uniforms = {}, int divisor = 1) = 0;

  // Binds the paper, noise and hatching textures of the job's seed to `program`'s uPaper,
  // uNoiseLow, uNoiseHigh, uHatchA, uHatchB on the next free texture units of the draw or pass
  // in progress (call it from the draw's or pass's uniforms callback).
  virtual void bindProcedural(const gl::Program& program) = 0;

  // Binds the image-based lighting of the job's environment (or, when the job names none, the
  // built-in `builtin`: "studio" or "white") to `program`'s uIrradiance, uSpecularEnv and
  // uBrdfLut on the next free units, and sets uSpecularLayers and uViewToWorld. Call it from
  // the draw's uniforms callback. Prefiltering happens once per environment per process.
  virtual void bindEnvironment(const gl::Program& program, const std::string& builtin) = 0;

  // The frame's camera: view and projection matrices.
  virtual const View& view() const = 0;

  // Background uniforms for final passes that composite themselves (uBackground: rgb + 1 when
  // opaque, 0 when transparent).
  void setBackground(const gl::Program& program) const;

  // The frame's result: a premultiplied RGBA8 texture (alpha = coverage). An opaque image
  // (alpha 1 everywhere) is read back as is; otherwise it is composited over the background.
  virtual void present(GLuint texture) = 0;

 protected:
  StyleContext(const RenderJob& job, const Scene& scene) : job_(job), scene_(scene) {}
  const RenderJob& job_;
  const Scene& scene_;
};

// How a style draws a frame: its whole GL side (styles/<name>_style.cpp).
using RenderFunction = void (*)(StyleContext& context, const ParamSet& params);

// A technique: its schema (GL-free, styles/<name>_info.cpp) and its render function.
class Style {
 public:
  Style(StyleInfo info, RenderFunction render) : info_(std::move(info)), render_(render) {}
  const StyleInfo& info() const { return info_; }
  void render(StyleContext& context, const ParamSet& params) const { render_(context, params); }

 private:
  StyleInfo info_;
  RenderFunction render_;
};

// The render functions of the registered styles.
void renderPhong(StyleContext& context, const ParamSet& params);
void renderCel(StyleContext& context, const ParamSet& params);
void renderPencil(StyleContext& context, const ParamSet& params);
void renderWatercolor(StyleContext& context, const ParamSet& params);
void renderGooch(StyleContext& context, const ParamSet& params);
void renderPbr(StyleContext& context, const ParamSet& params);

// Sets each uniform of `program` to a number parameter, as {uniform, parameter} pairs:
// setNumbers(prog, p, {{"uAlpha", "alpha"}, {"uBeta", "beta"}}).
void setNumbers(const gl::Program& program, const ParamSet& params,
                std::initializer_list<std::pair<const char*, const char*>> uniformsToParams);

// Every registered style (style_registry.cpp), in display order.
const std::vector<Style>& registeredStyles();
// The style of that name, or nullptr.
const Style* findStyle(const std::string& name);

}  // namespace atelier
