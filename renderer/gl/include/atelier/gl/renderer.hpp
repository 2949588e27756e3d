#pragma once
// The renderer: draws a Scene for a RenderJob in the GL context current on the calling thread.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "atelier/core/image.hpp"
#include "atelier/core/render_job.hpp"
#include "atelier/core/render_passes.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/gl/gl_context.hpp"

namespace atelier {

struct RenderTimings {
  double uploadMs = 0;    // first use of a scene in this context: meshes and textures
  double drawMs = 0;      // all passes, GPU finished
  double readbackMs = 0;  // glReadPixels + un-premultiply/flip
  double passesMs = 0;    // the passes' draw, read back and assembled (RenderJob::passes)
};

struct RenderResult {
  Image image;
  std::vector<PassImage> passes;  // the job's passes (RenderJob::passes), in passesOf order
  int samplesUsed = 1;            // after clamping to the driver's GL_MAX_SAMPLES
  RenderTimings timings;
};

class Renderer {
 public:
  // Must be constructed, used and destroyed on the thread where `context` is current.
  explicit Renderer(GlContext& context);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders the scene. Uploads it to this context on first use (kept until forget()).
  // Throws Error(kInvalidArgument) for an invalid job, Error(kNotFound) for an unknown style,
  // Error(kLimitExceeded) when the size exceeds the driver's limits, Error(kInternal) on a GL
  // failure, and Error(kTimeout) at the first pass boundary after `deadline` (none by
  // default: then no pass waits for another).
  RenderResult render(const Scene& scene, const RenderJob& job,
                      std::chrono::steady_clock::time_point deadline =
                          std::chrono::steady_clock::time_point::max());

  // The job's view in each of `styles`, labelled and laid out by composeSheet in `columns`
  // (0 = as square as possible). The job's params are not applied (their names differ per
  // style). Timings are summed over the cells. Throws like render() and composeSheet().
  RenderResult renderSheet(const Scene& scene, const RenderJob& job,
                           const std::vector<std::string>& styles, int columns,
                           std::chrono::steady_clock::time_point deadline =
                               std::chrono::steady_clock::time_point::max());

  // Drops this context's GPU copy of a scene.
  void forget(std::uint64_t sceneId);

  // Frame memory (scene targets and pass textures; with llvmpipe in this process's RAM) kept
  // between renders for reuse. Scenes are not counted (see forget()).
  std::size_t retainedBytes() const;
  // Frees kept frame memory, pass textures and least recently used targets first, until at
  // most `keepBytes` remain. Between renders only.
  void releaseRetained(std::size_t keepBytes);
  // The frame memory a render of `job` (its style, size and samples) allocates at most: from
  // the largest footprint per pixel measured for job.style by this renderer, or the worst case
  // (frameBytesWorstCase) for a style not rendered yet. Kept memory may be reused, not counted.
  std::size_t frameBytesEstimate(const RenderJob& job) const;
  // Whether a frame of `style` was measured in this process (frameBytesEstimate is not the
  // worst case).
  bool hasFootprint(const std::string& style) const;
  // The frame memory of `job` as its style and parameters need it: measured by drawing the
  // job at 16x16 on a small sphere (a few ms), scaled to the job's size and samples. Throws
  // like render() (an invalid job fails here as it would there).
  std::size_t probeFrameBytes(const RenderJob& job);
  // The most any style at the job's size and samples may allocate (widest scene target, the
  // most pass textures a frame may use).
  std::size_t frameBytesWorstCase(const RenderJob& job) const;
  // Caps the frame memory held during later renders (kept memory included: it is freed first
  // when the cap is reached); a render that would need more throws Error(kLimitExceeded).
  // 0 = no cap.
  void limitFrameBytes(std::size_t bytes);
  // Whether the last render (or sheet cell) failed because it reached that cap.
  bool lastRenderHitFrameLimit() const;

  struct Impl;  // implementation detail (renderer.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace atelier
