// EGL plumbing: device platform first (selects an NVIDIA GPU where present), Mesa surfaceless as
// the fallback. eglGetDisplay(EGL_DEFAULT_DISPLAY) is never used: without X it fails.
#include "atelier/gl/gl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glew.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "atelier/core/error.hpp"

namespace atelier {

struct GlContext::Egl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw Error(ErrorCode::kGlUnavailable, "OpenGL unavailable: " + what);
}

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error " + std::to_string(e);
  }
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

std::optional<int> deviceFromEnvironment() {
  const char* env = std::getenv("ATELIER_EGL_DEVICE");
  if (!env || !*env) return std::nullopt;
  char* end = nullptr;
  long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > 1024)
    throw Error(ErrorCode::kInvalidArgument,
                std::string("ATELIER_EGL_DEVICE must be a device index >= 0, got '") + env + "'");
  return static_cast<int>(v);
}

struct Candidate {
  EGLDisplay display;
  std::string platform;
};

// Lists the EGL devices; empty when the client lacks EGL_EXT_platform_device.
std::vector<EGLDeviceEXT> queryDevices() {
  const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(clientExt, "EGL_EXT_platform_device")) return {};
  auto queryDevicesExt =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (!queryDevicesExt) return {};
  EGLint count = 0;
  if (!queryDevicesExt(0, nullptr, &count) || count <= 0) return {};
  std::vector<EGLDeviceEXT> devices(count);
  queryDevicesExt(count, devices.data(), &count);
  devices.resize(count);
  return devices;
}

bool isSoftwareDevice(EGLDeviceEXT device) {
  auto queryDeviceString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (!queryDeviceString) return false;
  return hasExtension(queryDeviceString(device, EGL_EXTENSIONS), "EGL_MESA_device_software");
}

// Display candidates in order of preference for the requested device.
std::vector<Candidate> candidates(std::optional<int> requested, int slot) {
  std::vector<Candidate> out;
  const std::vector<EGLDeviceEXT> devices = queryDevices();
  if (requested) {
    if (*requested >= static_cast<int>(devices.size()))
      throw Error(ErrorCode::kInvalidArgument, "EGL device " + std::to_string(*requested) +
                                                   " does not exist (found " +
                                                   std::to_string(devices.size()) + ")");
    out.push_back({eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[*requested], nullptr),
                   "device " + std::to_string(*requested) + " (EGL_EXT_platform_device)"});
    return out;
  }
  for (size_t i = 0; i < devices.size(); ++i) {
    if (isSoftwareDevice(devices[i])) continue;
    out.push_back({eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                   "device " + std::to_string(i) + " (EGL_EXT_platform_device)"});
  }
  const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (hasExtension(clientExt, "EGL_MESA_platform_surfaceless"))
    out.push_back(
        {eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
         "surfaceless (Mesa)"});
  for (size_t i = 0; i < devices.size(); ++i) {
    if (!isSoftwareDevice(devices[i])) continue;
    out.push_back({eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                   "device " + std::to_string(i) + " (EGL_EXT_platform_device, software)"});
  }
  const bool hardware = std::any_of(devices.begin(), devices.end(),
                                    [](EGLDeviceEXT d) { return !isSoftwareDevice(d); });
  if (!hardware && !out.empty() && slot > 0)
    std::rotate(out.begin(), out.begin() + slot % static_cast<int>(out.size()), out.end());
  return out;
}

int glInt(GLenum name) {
  GLint v = 0;
  glGetIntegerv(name, &v);
  return v;
}

std::string glString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace

std::unique_ptr<GlContext> GlContext::create(const GlContextOptions& options) {
  const std::optional<int> requested = options.device ? options.device : deviceFromEnvironment();
  std::unique_ptr<GlContext> self(new GlContext());
  self->egl_ = std::make_unique<Egl>();
  Egl& egl = *self->egl_;

  std::string lastError = "no EGL platform (need EGL_EXT_platform_device or Mesa surfaceless)";
  for (const Candidate& c : candidates(requested, options.slot)) {
    EGLint major = 0, minor = 0;
    if (c.display == EGL_NO_DISPLAY || !eglInitialize(c.display, &major, &minor)) {
      lastError = "eglInitialize failed on " + c.platform + ": " + eglErrorName(eglGetError());
      continue;
    }
    egl.display = c.display;
    self->info_.platform = c.platform;
    self->info_.eglVersion = std::to_string(major) + "." + std::to_string(minor);
    break;
  }
  if (egl.display == EGL_NO_DISPLAY) fail(lastError);

  if (!eglBindAPI(EGL_OPENGL_API))
    fail("eglBindAPI(EGL_OPENGL_API): " + eglErrorName(eglGetError()));

  // EGL_SURFACE_TYPE must be given: its default (WINDOW) matches no config headless.
  const EGLint configAttribs[] = {EGL_SURFACE_TYPE,
                                  EGL_PBUFFER_BIT,
                                  EGL_RENDERABLE_TYPE,
                                  EGL_OPENGL_BIT,
                                  EGL_RED_SIZE,
                                  8,
                                  EGL_GREEN_SIZE,
                                  8,
                                  EGL_BLUE_SIZE,
                                  8,
                                  EGL_ALPHA_SIZE,
                                  8,
                                  EGL_DEPTH_SIZE,
                                  24,
                                  EGL_NONE};
  EGLConfig config = nullptr;
  EGLint numConfigs = 0;
  if (!eglChooseConfig(egl.display, configAttribs, &config, 1, &numConfigs) || numConfigs < 1) {
    fail("no EGL config with OpenGL and 8-bit RGBA on " + self->info_.platform);
  }
  const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                   3,
                                   EGL_CONTEXT_MINOR_VERSION,
                                   3,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                   EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                   EGL_NONE};
  egl.context = eglCreateContext(egl.display, config, EGL_NO_CONTEXT, contextAttribs);
  if (egl.context == EGL_NO_CONTEXT) {
    const std::string why = eglErrorName(eglGetError());
    fail("cannot create an OpenGL 3.3 core context on " + self->info_.platform + ": " + why);
  }
  self->makeCurrent();

  // Debian's GLEW is a GLX build: glewInit() reports GLEW_ERROR_NO_GLX_DISPLAY after it has
  // loaded every core entry point, so that value is success here.
  const GLenum glewStatus = glewInit();
  if (glewStatus != GLEW_OK && glewStatus != GLEW_ERROR_NO_GLX_DISPLAY)
    fail(std::string("glewInit: ") + reinterpret_cast<const char*>(glewGetErrorString(glewStatus)));
  if (!glGenFramebuffers || !glBlitFramebuffer) fail("GL 3.x entry points missing after glewInit");

  GlInfo& info = self->info_;
  const int glMajor = glInt(GL_MAJOR_VERSION), glMinor = glInt(GL_MINOR_VERSION);
  if (glMajor * 10 + glMinor < 33)
    fail("OpenGL " + std::to_string(glMajor) + "." + std::to_string(glMinor) +
         " is older than the 3.3 required");
  info.vendor = glString(GL_VENDOR);
  info.renderer = glString(GL_RENDERER);
  info.software = isSoftwareRenderer(info.renderer);
  info.version = glString(GL_VERSION);
  info.glslVersion = glString(GL_SHADING_LANGUAGE_VERSION);
  info.maxSamples = glInt(GL_MAX_SAMPLES);
  info.maxTextureSize = glInt(GL_MAX_TEXTURE_SIZE);
  info.maxRenderbufferSize = glInt(GL_MAX_RENDERBUFFER_SIZE);
  GLint dims[2] = {0, 0};
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
  info.maxViewportWidth = dims[0];
  info.maxViewportHeight = dims[1];
  while (glGetError() != GL_NO_ERROR) {
  }
  return self;
}

GlContext::~GlContext() {
  if (!egl_ || egl_->display == EGL_NO_DISPLAY) return;
  eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (egl_->context != EGL_NO_CONTEXT) eglDestroyContext(egl_->display, egl_->context);
  // eglTerminate is not called: displays are shared per platform/device in the process, and
  // terminating one would invalidate every other context on it.
}

void GlContext::makeCurrent() {
  if (!eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl_->context))
    throw Error(ErrorCode::kInternal, "eglMakeCurrent failed: " + eglErrorName(eglGetError()));
}

void GlContext::release() {
  eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

}  // namespace atelier
