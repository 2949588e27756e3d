#include "readback.hpp"

#include <GL/glew.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace atelier {

Image convertPremultiplied(const std::uint8_t* src, int width, int height,
                           const Background& background) {
  Image out(width, height);
  const size_t stride = static_cast<size_t>(width) * 4;
  int bg[3];
  for (int i = 0; i < 3; ++i)
    bg[i] = static_cast<int>(std::lround(std::clamp(background.color[i], 0.0f, 1.0f) * 255.0f));
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* in = src + stride * (height - 1 - y);  // GL rows are bottom-up
    std::uint8_t* o = out.rgba.data() + stride * y;
    for (int x = 0; x < width; ++x, in += 4, o += 4) {
      const int a = in[3];
      if (background.transparent) {
        if (a == 0) {
          o[0] = o[1] = o[2] = o[3] = 0;
          continue;
        }
        for (int c = 0; c < 3; ++c)
          o[c] = static_cast<std::uint8_t>(std::min(255, (in[c] * 255 + a / 2) / a));
        o[3] = static_cast<std::uint8_t>(a);
      } else {
        for (int c = 0; c < 3; ++c)
          o[c] = static_cast<std::uint8_t>(std::min(255, in[c] + (bg[c] * (255 - a) + 127) / 255));
        o[3] = 255;
      }
    }
  }
  return out;
}

Image readBack(int width, int height, const Background& background) {
  std::vector<std::uint8_t> pixels(static_cast<size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  return convertPremultiplied(pixels.data(), width, height, background);
}

}  // namespace atelier
