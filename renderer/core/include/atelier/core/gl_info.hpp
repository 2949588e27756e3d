#pragma once
// What a GL context is (driver, versions, limits): plain data, so that GL-free code (the HTTP
// side's /api/v1/info, the render service interface) can report it without a GL header.
#include <string>

namespace atelier {

struct GlInfo {
  std::string platform;  // "device 0 (EGL_EXT_platform_device)" or "surfaceless (Mesa)"
  std::string eglVersion;
  std::string vendor;
  std::string renderer;
  std::string version;
  std::string glslVersion;
  int maxSamples = 0;
  int maxTextureSize = 0;
  int maxRenderbufferSize = 0;
  int maxViewportWidth = 0;
  int maxViewportHeight = 0;
};

}  // namespace atelier
