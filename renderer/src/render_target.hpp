#pragma once
// The framebuffer the scene is drawn into: colour attachments of given formats plus depth,
// multisampled (then resolved into single-sampled textures by a shader pass) or drawn into the
// textures directly when samples = 1.
#include <vector>

#include "gl_resources.hpp"

namespace atelier {

class RenderTarget {
 public:
  // formats[i] is the format of fragment output i, GL_NONE for outputs not kept.
  // Allocates the framebuffers. Throws Error(kLimitExceeded) when the driver cannot allocate
  // them (out of memory, incomplete framebuffer).
  RenderTarget(int width, int height, int samples, std::vector<GLenum> formats);

  bool matches(int width, int height, int samples, const std::vector<GLenum>& formats) const {
    return width == width_ && height == height_ && samples == samples_ && formats == formats_;
  }
  // Bytes of GPU memory a target of this shape takes (colour samples + depth + resolve copies).
  static double bytesNeeded(int width, int height, int samples, const std::vector<GLenum>& formats);

  // Binds the framebuffer to draw into, enables every attachment, sets the viewport.
  void bindForDrawing() const;
  // Resolves the multisampled attachments selected by `mask` (bit i = attachment i) with
  // `resolver` (shaders/resolve.frag, drawn as one triangle from `emptyVao`). Leaves the
  // program, vertex array and framebuffer unbound and texture unit 0 active.
  void resolve(unsigned mask, const gl::Program& resolver, GLuint emptyVao) const;
  // The single-sampled texture of attachment i.
  GLuint texture(int i) const { return textures_[i].id(); }

 private:
  int width_, height_, samples_;
  std::vector<GLenum> formats_;
  gl::Framebuffer msaaFbo_;
  std::vector<gl::Texture> msaaColors_;  // GL_TEXTURE_2D_MULTISAMPLE
  gl::Renderbuffer depth_;
  gl::Framebuffer fbo_;  // the textures; drawn into directly when samples == 1
  std::vector<gl::Texture> textures_;
};

}  // namespace atelier
