// Texture decoding (stb_image from memory) as a model's embedded or referenced image: any
// bytes, including headers that declare huge images (refused before allocation).
#include <cstdint>
#include <string>

#include "texture_decode.hpp"

// stb_image compiled here, instrumented: Debian's libstb.so is not, and the executable's
// definitions take the place of the shared library's for decodeTexture's calls.
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string why;
  const auto image = atelier::decodeTexture(data, size, "fuzz", why);
  if (image &&
      (image->width > atelier::kMaxTextureSide || image->height > atelier::kMaxTextureSide ||
       image->rgba.size() != static_cast<std::size_t>(image->width) * image->height * 4))
    __builtin_trap();
  return 0;
}
