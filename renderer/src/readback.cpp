#include "readback.hpp"

#include <GL/glew.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace atelier {

namespace {

// Converts one row of premultiplied RGBA in place.
void convertRow(std::uint8_t* p, int width, const int bg[3], bool transparent) {
  for (int x = 0; x < width; ++x, p += 4) {
    const int a = p[3];
    if (a == 255) continue;  // opaque (most pixels): premultiplied = straight
    if (transparent) {
      if (a == 0) {
        p[0] = p[1] = p[2] = 0;
        continue;
      }
      for (int c = 0; c < 3; ++c)
        p[c] = static_cast<std::uint8_t>(std::min(255, (p[c] * 255 + a / 2) / a));
    } else {
      for (int c = 0; c < 3; ++c)
        p[c] = static_cast<std::uint8_t>(std::min(255, p[c] + (bg[c] * (255 - a) + 127) / 255));
      p[3] = 255;
    }
  }
}

// Flips `img` (bottom row first, as GL returns it) to top row first and converts every row.
void convertInPlace(Image& img, const Background& background) {
  int bg[3];
  for (int i = 0; i < 3; ++i)
    bg[i] = static_cast<int>(std::lround(std::clamp(background.color[i], 0.0f, 1.0f) * 255.0f));
  const size_t stride = static_cast<size_t>(img.width) * 4;
  std::vector<std::uint8_t> spare(stride);
  for (int y = 0; y < img.height / 2; ++y) {
    std::uint8_t* top = img.rgba.data() + stride * y;
    std::uint8_t* bottom = img.rgba.data() + stride * (img.height - 1 - y);
    std::memcpy(spare.data(), top, stride);
    std::memcpy(top, bottom, stride);
    std::memcpy(bottom, spare.data(), stride);
    convertRow(top, img.width, bg, background.transparent);
    convertRow(bottom, img.width, bg, background.transparent);
  }
  if (img.height % 2)
    convertRow(img.rgba.data() + stride * (img.height / 2), img.width, bg, background.transparent);
}

}  // namespace

Image convertPremultiplied(const std::uint8_t* src, int width, int height,
                           const Background& background) {
  Image out(width, height);
  std::copy(src, src + static_cast<size_t>(width) * height * 4, out.rgba.begin());
  convertInPlace(out, background);
  return out;
}

Image readBack(int width, int height, const Background& background) {
  // Read straight into the image and convert there: one buffer (fresh memory is page faults).
  Image out(width, height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, out.rgba.data());
  convertInPlace(out, background);
  return out;
}

}  // namespace atelier
