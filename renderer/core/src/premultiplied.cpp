#include "atelier/core/premultiplied.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace atelier {

Image convertPremultiplied(const std::uint8_t* premultiplied, int width, int height,
                           const Background& background) {
  Image out(width, height);
  const size_t stride = static_cast<size_t>(width) * 4;
  // Over an opaque background, colour + background x (1 - alpha): one table per channel,
  // indexed by alpha, so the loop has no division and no branch.
  std::array<std::array<std::uint8_t, 256>, 3> under{};
  for (int c = 0; c < 3; ++c) {
    const int bg =
        static_cast<int>(std::lround(std::clamp(background.color[c], 0.0f, 1.0f) * 255.0f));
    for (int a = 0; a < 256; ++a)
      under[c][a] = static_cast<std::uint8_t>((bg * (255 - a) + 127) / 255);
  }
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* in = premultiplied + stride * (height - 1 - y);  // GL rows are bottom-up
    std::uint8_t* o = out.rgba.data() + stride * y;
    if (background.transparent) {
      for (int x = 0; x < width; ++x, in += 4, o += 4) {
        const int a = in[3];
        if (a == 255 || a == 0) {  // opaque: already straight; empty: stays (0, 0, 0, 0)
          o[0] = in[0], o[1] = in[1], o[2] = in[2], o[3] = in[3];
          continue;
        }
        for (int c = 0; c < 3; ++c)
          o[c] = static_cast<std::uint8_t>(std::min(255, (in[c] * 255 + a / 2) / a));
        o[3] = static_cast<std::uint8_t>(a);
      }
    } else {
      for (int x = 0; x < width; ++x, in += 4, o += 4) {
        const int a = in[3];
        for (int c = 0; c < 3; ++c)
          o[c] = static_cast<std::uint8_t>(std::min(255, in[c] + under[c][a]));
        o[3] = 255;
      }
    }
  }
  return out;
}

}  // namespace atelier
