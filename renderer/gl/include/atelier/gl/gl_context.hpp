#pragma once
// A headless OpenGL 3.3+ core context on EGL: no X, no window system, no /dev/dri needed.
#include <memory>
#include <optional>
#include <string>

#include "atelier/core/gl_info.hpp"

namespace atelier {

struct GlContextOptions {
  // EGL device index (as listed by eglQueryDevicesEXT). Unset: the ATELIER_EGL_DEVICE
  // environment variable, else the first hardware device, else Mesa's surfaceless platform.
  std::optional<int> device;
  // Without a GPU, contexts on one EGL display share one llvmpipe rasteriser and serialise;
  // slot N picks the N-th software display (surfaceless, then software devices, wrapping) so
  // that several workers render in parallel (+17% with two, docs/PERFORMANCE.md). Ignored
  // when a device is requested or a hardware device exists.
  int slot = 0;
};

class GlContext {
 public:
  // Opens an EGL display, creates a context and makes it current on the calling thread.
  // Throws Error(kGlUnavailable) with a one-line reason when no EGL display, config, context
  // or OpenGL 3.3 is available, and Error(kInvalidArgument) for a device index out of range.
  static std::unique_ptr<GlContext> create(const GlContextOptions& options = {});
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on the calling thread (it must not be current elsewhere).
  void makeCurrent();
  // Releases the context from the calling thread.
  void release();

  const GlInfo& info() const { return info_; }

 private:
  GlContext() = default;
  struct Egl;
  std::unique_ptr<Egl> egl_;
  GlInfo info_;
};

}  // namespace atelier
