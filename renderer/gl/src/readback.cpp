#include "readback.hpp"

#include "atelier/core/premultiplied.hpp"

#include <GL/glew.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace atelier {

Image readBack(int width, int height, const Background& background) {
  // One buffer per thread, reused: a fresh one every frame was page faults (100 ms at 2048^2).
  thread_local std::vector<std::uint8_t> pixels;
  pixels.resize(static_cast<size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  Image out = convertPremultiplied(pixels.data(), width, height, background);
  if (pixels.size() > (64u << 20)) std::vector<std::uint8_t>().swap(pixels);  // keep up to 64 MB
  return out;
}

}  // namespace atelier
