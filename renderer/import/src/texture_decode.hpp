#pragma once
// Texture images from untrusted bytes (files beside a model, or embedded in it).
#include <cstddef>
#include <optional>
#include <string>

#include "atelier/core/scene.hpp"

namespace atelier {

constexpr int kMaxTextureSide = 16384;
// Pixels one image may declare before it is decoded (8192x8192: 256 MiB of RGBA).
constexpr std::size_t kMaxDecodedPixels = std::size_t{8192} * 8192;

// Decodes PNG, JPEG, TGA, BMP, PSD, GIF, HDR or PIC bytes (stb_image) to 8-bit RGBA, top row
// first. The header is read first: an image declaring more than kMaxTextureSide pixels on a
// side is refused before anything is allocated for it. nullopt with `why` for bytes that are
// not such an image or are too large; `source` names it in the result.
std::optional<TextureImage> decodeTexture(const unsigned char* bytes, std::size_t size,
                                          const std::string& source, std::string& why);

// Halves `image` (2x2 box filter, in its stored sRGB values) until neither side exceeds
// `maxSide` and it has at most `maxPixels` pixels, never below 1x1. Returns how many times it
// was halved (0: unchanged).
int fitTexture(TextureImage& image, int maxSide, std::size_t maxPixels);

}  // namespace atelier
