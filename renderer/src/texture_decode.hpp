#pragma once
// Texture images from untrusted bytes (files beside a model, or embedded in it).
#include <cstddef>
#include <optional>
#include <string>

#include "atelier/scene.hpp"

namespace atelier {

constexpr int kMaxTextureSide = 16384;

// Decodes PNG, JPEG, TGA, BMP, PSD, GIF, HDR or PIC bytes (stb_image) to 8-bit RGBA, top row
// first. The header is read first: an image declaring more than kMaxTextureSide pixels on a
// side is refused before anything is allocated for it. nullopt with `why` for bytes that are
// not such an image or are too large; `source` names it in the result.
std::optional<TextureImage> decodeTexture(const unsigned char* bytes, std::size_t size,
                                          const std::string& source, std::string& why);

}  // namespace atelier
