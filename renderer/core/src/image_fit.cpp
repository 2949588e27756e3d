#include "atelier/core/image_fit.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "atelier/core/error.hpp"

namespace atelier {

Image fitImage(const Image& image, int width, int height, std::array<std::uint8_t, 4> background) {
  if (width < 1 || height < 1)
    throw Error(ErrorCode::kInvalidArgument, "a fitted image needs a box of at least 1x1");
  Image out(width, height);
  for (std::size_t i = 0; i < out.rgba.size(); i += 4)
    std::copy(background.begin(), background.end(), out.rgba.begin() + static_cast<long>(i));
  if (image.width < 1 || image.height < 1) return out;
  const double scale = std::min({1.0, double(width) / image.width, double(height) / image.height});
  const int w = std::max(1, static_cast<int>(std::lround(image.width * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(image.height * scale)));
  const int x0 = (width - w) / 2, y0 = (height - h) / 2;
  // Box filter: each output pixel averages the source rectangle it covers, the colour weighted
  // by alpha (premultiplied sums), then composited over the background.
  std::vector<double> sums(4);
  for (int y = 0; y < h; ++y) {
    const int sy0 = y * image.height / h, sy1 = std::max(sy0 + 1, (y + 1) * image.height / h);
    for (int x = 0; x < w; ++x) {
      const int sx0 = x * image.width / w, sx1 = std::max(sx0 + 1, (x + 1) * image.width / w);
      std::fill(sums.begin(), sums.end(), 0.0);
      for (int sy = sy0; sy < sy1; ++sy)
        for (int sx = sx0; sx < sx1; ++sx) {
          const std::uint8_t* p = image.pixel(sx, sy);
          const double a = p[3] / 255.0;
          for (int c = 0; c < 3; ++c) sums[c] += p[c] * a;
          sums[3] += a;
        }
      const double n = double(sy1 - sy0) * (sx1 - sx0);
      const double alpha = sums[3] / n;
      std::uint8_t* o = out.pixel(x0 + x, y0 + y);
      const double bgA = background[3] / 255.0;
      const double outA = alpha + bgA * (1.0 - alpha);
      for (int c = 0; c < 3; ++c) {
        const double premultiplied = sums[c] / n + background[c] * bgA * (1.0 - alpha);
        o[c] = static_cast<std::uint8_t>(
            std::clamp(std::lround(outA > 0 ? premultiplied / outA : 0.0), 0L, 255L));
      }
      o[3] = static_cast<std::uint8_t>(std::clamp(std::lround(outA * 255.0), 0L, 255L));
    }
  }
  return out;
}

}  // namespace atelier
