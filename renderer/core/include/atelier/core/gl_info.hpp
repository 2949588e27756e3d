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
  // A CPU rasteriser (Mesa's llvmpipe or softpipe, SwiftShader): isSoftwareRenderer(renderer).
  bool software = false;
};

// Whether a GL_RENDERER string names a CPU rasteriser: what a GPU node gets when its driver's
// EGL library is missing (the NVIDIA runtime without the graphics capability) and Mesa steps in.
bool isSoftwareRenderer(const std::string& renderer);

}  // namespace atelier
