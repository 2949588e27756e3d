#pragma once
// The framebuffer the scene is drawn into: multisampled colour attachments of given formats and
// a multisampled depth texture, resolved by a shader pass (shaders/resolve.frag) into
// single-sampled textures. One sample is a multisampled texture of one sample, so every frame
// takes the same path.
#include <vector>

#include "gl_resources.hpp"

namespace atelier {

// Fragment output i of the scene pass: the format its samples are drawn in and the format of
// resolved texture i (either may be GL_NONE: resolve.frag may fill a texture from other
// attachments' samples).
struct Attachment {
  GLenum sampleFormat;
  GLenum resolvedFormat;
  bool operator==(const Attachment&) const = default;
};

// Bytes one pixel of a texture of this internal format takes (GL_NONE: 0).
double bytesPerPixel(GLenum format);

class RenderTarget {
 public:
  // attachments[i] describes fragment output i. Allocates the framebuffers. Throws
  // Error(kLimitExceeded) when the driver cannot allocate them (out of memory, incomplete).
  RenderTarget(int width, int height, int samples, std::vector<Attachment> attachments);

  bool matches(int width, int height, int samples, const std::vector<Attachment>& a) const {
    return width == width_ && height == height_ && samples == samples_ && a == attachments_;
  }
  // Bytes of GPU memory a target of this shape takes (samples + depth + resolved textures).
  static double bytesNeeded(int width, int height, int samples,
                            const std::vector<Attachment>& attachments);
  double bytes() const { return bytesNeeded(width_, height_, samples_, attachments_); }
  const std::vector<Attachment>& attachments() const { return attachments_; }

  // Binds the multisampled framebuffer to draw into and sets the viewport.
  void bindForDrawing() const;
  // Fills every resolved texture with `resolver` (resolve.frag built for these attachments and
  // sample count, its other uniforms set), one triangle from `emptyVao`: sample attachment i on
  // uSamples<i>, the depth samples on uDepthSamples. Leaves the program, vertex array and
  // framebuffer unbound and texture unit 0 active.
  void resolve(const gl::Program& resolver, GLuint emptyVao) const;
  // The resolved texture of attachment i.
  GLuint texture(int i) const { return textures_[i].id(); }

 private:
  int width_, height_, samples_;
  std::vector<Attachment> attachments_;
  gl::Framebuffer msaaFbo_;
  std::vector<gl::Texture> sampleTextures_;  // GL_TEXTURE_2D_MULTISAMPLE per attachment
  gl::Texture depth_;                        // GL_TEXTURE_2D_MULTISAMPLE, GL_DEPTH_COMPONENT24
  gl::Framebuffer fbo_;                      // the resolved textures
  std::vector<gl::Texture> textures_;
};

}  // namespace atelier
