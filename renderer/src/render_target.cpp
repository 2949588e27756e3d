#include "render_target.hpp"

#include <string>

#include "atelier/error.hpp"

namespace atelier {

namespace {

void checkComplete(const char* what) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  gl::checkError(what);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw Error(ErrorCode::kLimitExceeded, std::string(what) + ": framebuffer incomplete (status " +
                                               std::to_string(status) + ")");
}

double bytesPerPixel(GLenum format) {
  switch (format) {
    case GL_NONE: return 0;
    case GL_RGBA16F: return 8;
    case GL_RGBA32F: return 16;
    case GL_R8: return 1;
    default: return 4;
  }
}

// Fragment output i goes to attachment i; GL_NONE formats are outputs nobody reads.
std::vector<GLenum> drawBuffers(const std::vector<GLenum>& formats) {
  std::vector<GLenum> b;
  for (size_t i = 0; i < formats.size(); ++i)
    b.push_back(formats[i] == GL_NONE ? GL_NONE : GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i));
  return b;
}

}  // namespace

double RenderTarget::bytesNeeded(int width, int height, int samples,
                                 const std::vector<GLenum>& formats) {
  double perSample = 4;  // depth 24 + padding
  double resolved = 0;
  for (GLenum f : formats) {
    perSample += bytesPerPixel(f);
    resolved += bytesPerPixel(f);
  }
  const double pixels = static_cast<double>(width) * height;
  return pixels * (perSample * samples + (samples > 1 ? resolved : 0));
}

RenderTarget::RenderTarget(int width, int height, int samples, std::vector<GLenum> formats)
    : width_(width), height_(height), samples_(samples), formats_(std::move(formats)) {
  depth_ = gl::makeRenderbuffer();
  glBindRenderbuffer(GL_RENDERBUFFER, depth_.id());
  if (samples > 1) {
    msaaFbo_ = gl::makeFramebuffer();
    glBindFramebuffer(GL_FRAMEBUFFER, msaaFbo_.id());
    for (size_t i = 0; i < formats_.size(); ++i) {
      if (formats_[i] == GL_NONE) {
        msaaColors_.emplace_back();
        continue;
      }
      gl::Texture tex = gl::makeTexture();
      glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, tex.id());
      glTexImage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, samples, formats_[i], width, height,
                              GL_TRUE);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i),
                             GL_TEXTURE_2D_MULTISAMPLE, tex.id(), 0);
      msaaColors_.push_back(std::move(tex));
    }
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_.id());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
    const auto buffers = drawBuffers(formats_);
    glDrawBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
    checkComplete("multisampled framebuffer");
  } else {
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  }

  fbo_ = gl::makeFramebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  for (size_t i = 0; i < formats_.size(); ++i) {
    if (formats_[i] == GL_NONE) {
      textures_.emplace_back();
      continue;
    }
    gl::Texture tex = gl::makeTexture();
    glBindTexture(GL_TEXTURE_2D, tex.id());
    const bool isFloat = formats_[i] == GL_RGBA16F || formats_[i] == GL_RGBA32F;
    glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(formats_[i]), width, height, 0, GL_RGBA,
                 isFloat ? GL_FLOAT : GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i),
                           GL_TEXTURE_2D, tex.id(), 0);
    textures_.push_back(std::move(tex));
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  if (samples <= 1)
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
  const auto buffers = drawBuffers(formats_);
  glDrawBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
  checkComplete("framebuffer");
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void RenderTarget::bindForDrawing() const {
  glBindFramebuffer(GL_FRAMEBUFFER, samples_ > 1 ? msaaFbo_.id() : fbo_.id());
  glViewport(0, 0, width_, height_);
}

void RenderTarget::resolve(unsigned mask, const gl::Program& resolver, GLuint emptyVao) const {
  if (samples_ <= 1) return;
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  glViewport(0, 0, width_, height_);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  std::vector<GLenum> buffers = drawBuffers(formats_);
  unsigned present = 0;
  for (size_t i = 0; i < formats_.size(); ++i) {
    if (formats_[i] == GL_NONE || !(mask & (1u << i))) {
      buffers[i] = GL_NONE;  // left as it was
      continue;
    }
    present |= 1u << i;
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(i));
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, msaaColors_[i].id());
  }
  glDrawBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
  glUseProgram(resolver.id());
  const char* names[] = {"uSamples0", "uSamples1", "uSamples2", "uSamples3"};
  for (int i = 0; i < 4; ++i) resolver.set(names[i], i);
  resolver.set("uSampleCount", samples_);
  resolver.set("uMask", static_cast<int>(present));
  glBindVertexArray(emptyVao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glUseProgram(0);
  for (size_t i = 0; i < formats_.size(); ++i) {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(i));
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
  }
  glActiveTexture(GL_TEXTURE0);
  const auto all = drawBuffers(formats_);
  glDrawBuffers(static_cast<GLsizei>(all.size()), all.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace atelier
