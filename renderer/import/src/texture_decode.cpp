#include "texture_decode.hpp"

#include <stb/stb_image.h>

#include "atelier/core/hdr_scan.hpp"

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

namespace atelier {

std::optional<TextureImage> decodeTexture(const unsigned char* bytes, size_t size,
                                          const std::string& source, std::string& why) {
  int w = 0, h = 0, n = 0;
  if (size > static_cast<size_t>(INT32_MAX)) {
    why = "file too large";
    return std::nullopt;
  }
  if (!stbi_info_from_memory(bytes, static_cast<int>(size), &w, &h, &n)) {
    why = stbi_failure_reason();
    return std::nullopt;
  }
  if (w > kMaxTextureSide || h > kMaxTextureSide) {
    why = "larger than " + std::to_string(kMaxTextureSide) + " pixels on a side";
    return std::nullopt;
  }
  if (static_cast<std::size_t>(w) * static_cast<std::size_t>(h) > kMaxDecodedPixels) {
    why = std::to_string(w) + "x" + std::to_string(h) + " pixels is more than 8192x8192";
    return std::nullopt;
  }
  // Debian's stb loops for ever on a Radiance file whose run-length data ends early.
  if (hdrRunsTruncated(std::span<const std::uint8_t>(bytes, size))) {
    why = "a Radiance (.hdr) image whose pixel data ends early";
    return std::nullopt;
  }
  stbi_uc* data = stbi_load_from_memory(bytes, static_cast<int>(size), &w, &h, &n, 4);
  if (!data) {
    why = stbi_failure_reason();
    return std::nullopt;
  }
  TextureImage t;
  t.source = source;
  t.width = w;
  t.height = h;
  t.rgba.assign(data, data + static_cast<size_t>(w) * h * 4);
  stbi_image_free(data);
  return t;
}

namespace {

// One halving: each output pixel the mean of its 2x2 block (the last row or column of an odd
// side is averaged with itself).
void halve(TextureImage& t) {
  const int w = std::max(1, t.width / 2), h = std::max(1, t.height / 2);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(w) * h * 4);
  const auto at = [&](int x, int y, int c) {
    x = std::min(x, t.width - 1);
    y = std::min(y, t.height - 1);
    return static_cast<unsigned>(t.rgba[(static_cast<std::size_t>(y) * t.width + x) * 4 + c]);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c) {
        const unsigned sum = at(2 * x, 2 * y, c) + at(2 * x + 1, 2 * y, c) +
                             at(2 * x, 2 * y + 1, c) + at(2 * x + 1, 2 * y + 1, c);
        out[(static_cast<std::size_t>(y) * w + x) * 4 + c] =
            static_cast<std::uint8_t>((sum + 2) / 4);
      }
  t.width = w;
  t.height = h;
  t.rgba = std::move(out);
}

}  // namespace

int fitTexture(TextureImage& image, int maxSide, std::size_t maxPixels) {
  int halvings = 0;
  const auto fits = [&] {
    return std::max(image.width, image.height) <= std::max(1, maxSide) &&
           static_cast<std::size_t>(image.width) * image.height <=
               std::max<std::size_t>(1, maxPixels);
  };
  while (!fits() && (image.width > 1 || image.height > 1)) {
    halve(image);
    ++halvings;
  }
  return halvings;
}

}  // namespace atelier
