#include "render_target.hpp"

#include <string>

#include "atelier/core/error.hpp"

namespace atelier {

namespace {

void checkComplete(const char* what) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  gl::checkError(what);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw Error(ErrorCode::kLimitExceeded, std::string(what) + ": framebuffer incomplete (status " +
                                               std::to_string(status) + ")");
}

// Fragment output i goes to attachment i; attachments without that format are not drawn.
std::vector<GLenum> drawBuffers(const std::vector<Attachment>& attachments,
                                GLenum Attachment::*format) {
  std::vector<GLenum> b;
  for (size_t i = 0; i < attachments.size(); ++i)
    b.push_back(attachments[i].*format == GL_NONE ? GL_NONE
                                                  : GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i));
  return b;
}

gl::Texture multisampled(GLenum format, int samples, int width, int height) {
  gl::Texture tex = gl::makeTexture();
  glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, tex.id());
  glTexImage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, samples, format, width, height, GL_TRUE);
  return tex;
}

}  // namespace

double bytesPerPixel(GLenum format) {
  switch (format) {
    case GL_NONE: return 0;
    case GL_RGBA16F: return 8;
    case GL_RGBA32F: return 16;
    case GL_R8: return 1;
    case GL_RG8: return 2;
    default: return 4;
  }
}

double RenderTarget::bytesNeeded(int width, int height, int samples,
                                 const std::vector<Attachment>& attachments) {
  double perSample = 4;  // depth 24 + padding
  double resolved = 0;
  for (const Attachment& a : attachments) {
    perSample += bytesPerPixel(a.sampleFormat);
    resolved += bytesPerPixel(a.resolvedFormat);
  }
  const double pixels = static_cast<double>(width) * height;
  return pixels * (perSample * samples + resolved);
}

RenderTarget::RenderTarget(int width, int height, int samples, std::vector<Attachment> attachments)
    : width_(width), height_(height), samples_(samples), attachments_(std::move(attachments)) {
  msaaFbo_ = gl::makeFramebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, msaaFbo_.id());
  for (size_t i = 0; i < attachments_.size(); ++i) {
    if (attachments_[i].sampleFormat == GL_NONE) {
      sampleTextures_.emplace_back();
      continue;
    }
    gl::Texture tex = multisampled(attachments_[i].sampleFormat, samples, width, height);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i),
                           GL_TEXTURE_2D_MULTISAMPLE, tex.id(), 0);
    sampleTextures_.push_back(std::move(tex));
  }
  depth_ = multisampled(GL_DEPTH_COMPONENT24, samples, width, height);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D_MULTISAMPLE,
                         depth_.id(), 0);
  glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
  const auto buffers = drawBuffers(attachments_, &Attachment::sampleFormat);
  glDrawBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
  checkComplete("multisampled framebuffer");

  fbo_ = gl::makeFramebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  for (size_t i = 0; i < attachments_.size(); ++i) {
    const GLenum format = attachments_[i].resolvedFormat;
    if (format == GL_NONE) {
      textures_.emplace_back();
      continue;
    }
    gl::Texture tex = gl::makeRenderTexture(format, width, height);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i),
                           GL_TEXTURE_2D, tex.id(), 0);
    textures_.push_back(std::move(tex));
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  const auto resolved = drawBuffers(attachments_, &Attachment::resolvedFormat);
  glDrawBuffers(static_cast<GLsizei>(resolved.size()), resolved.data());
  checkComplete("framebuffer");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void RenderTarget::bindForDrawing() const {
  glBindFramebuffer(GL_FRAMEBUFFER, msaaFbo_.id());
  glViewport(0, 0, width_, height_);
}

void RenderTarget::resolve(const gl::Program& resolver, GLuint emptyVao) const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  glViewport(0, 0, width_, height_);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glUseProgram(resolver.id());
  const char* names[] = {"uSamples0", "uSamples1", "uSamples2", "uSamples3"};
  for (size_t i = 0; i < attachments_.size() && i < 4; ++i) {
    if (attachments_[i].sampleFormat == GL_NONE) continue;
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(i));
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, sampleTextures_[i].id());
    resolver.set(names[i], static_cast<int>(i));
  }
  constexpr int kDepthUnit = 4;
  glActiveTexture(GL_TEXTURE0 + kDepthUnit);
  glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, depth_.id());
  resolver.set("uDepthSamples", kDepthUnit);
  glBindVertexArray(emptyVao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glUseProgram(0);
  for (int unit = 0; unit <= kDepthUnit; ++unit) {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
  }
  glActiveTexture(GL_TEXTURE0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace atelier
