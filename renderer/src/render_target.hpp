#pragma once
// Offscreen framebuffers for one output size: an optional multisampled colour+depth target and
// a single-sampled target that is drawn into (samples = 1) or resolved into (samples > 1).
#include "gl_resources.hpp"

namespace atelier {

class RenderTarget {
 public:
  // Allocates the framebuffers. Throws Error(kLimitExceeded) when the driver cannot allocate
  // them (out of memory, incomplete framebuffer).
  RenderTarget(int width, int height, int samples);

  bool matches(int width, int height, int samples) const {
    return width == width_ && height == height_ && samples == samples_;
  }
  // Binds the framebuffer to draw the scene into and sets the viewport.
  void bindForDrawing() const;
  // Resolves the multisampled image (if any) into the single-sampled one and binds it for
  // reading.
  void resolve() const;

 private:
  int width_, height_, samples_;
  gl::Framebuffer msaaFbo_;
  gl::Renderbuffer msaaColor_, msaaDepth_;
  gl::Framebuffer fbo_;
  gl::Texture color_;
  gl::Renderbuffer depth_;
};

}  // namespace atelier
