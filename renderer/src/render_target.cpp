#include "render_target.hpp"

#include <string>

#include "atelier/error.hpp"

namespace atelier {

namespace {

void checkComplete(const char* what) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  gl::checkError(what);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw Error(
        ErrorCode::kLimitExceeded,
        std::string(what) + ": framebuffer incomplete (status 0x" + std::to_string(status) + ")");
}

}  // namespace

RenderTarget::RenderTarget(int width, int height, int samples)
    : width_(width), height_(height), samples_(samples) {
  if (samples > 1) {
    msaaFbo_ = gl::makeFramebuffer();
    msaaColor_ = gl::makeRenderbuffer();
    msaaDepth_ = gl::makeRenderbuffer();
    glBindFramebuffer(GL_FRAMEBUFFER, msaaFbo_.id());
    glBindRenderbuffer(GL_RENDERBUFFER, msaaColor_.id());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              msaaColor_.id());
    glBindRenderbuffer(GL_RENDERBUFFER, msaaDepth_.id());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              msaaDepth_.id());
    checkComplete("multisampled framebuffer");
  }
  fbo_ = gl::makeFramebuffer();
  color_ = gl::makeTexture();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  glBindTexture(GL_TEXTURE_2D, color_.id());
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_.id(), 0);
  if (samples <= 1) {
    depth_ = gl::makeRenderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, depth_.id());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
  }
  checkComplete("framebuffer");
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void RenderTarget::bindForDrawing() const {
  glBindFramebuffer(GL_FRAMEBUFFER, samples_ > 1 ? msaaFbo_.id() : fbo_.id());
  glViewport(0, 0, width_, height_);
}

void RenderTarget::resolve() const {
  if (samples_ > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaaFbo_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_.id());
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
}

}  // namespace atelier
