#include "texture_decode.hpp"

#include <stb/stb_image.h>

#include <cstdint>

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

}  // namespace atelier
