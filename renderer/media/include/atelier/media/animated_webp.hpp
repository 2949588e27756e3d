#pragma once
// Animations from rendered frames: animated WebP (libwebp's WebPAnimEncoder).
#include <cstdint>
#include <vector>

#include "atelier/core/image.hpp"

namespace atelier {

struct AnimationOptions {
  double fps = 12;
  // -1: lossless (every frame decodes to exactly its still); 0-100: lossy at this quality.
  int quality = -1;
  int loops = 0;  // 0 = forever
};

// Encodes frames of one size as an animated WebP that shows each for 1/fps seconds. Throws
// Error(kInvalidArgument) for no frames, frames of different sizes or a bad option, and
// Error(kInternal) when libwebp fails.
std::vector<std::uint8_t> encodeAnimatedWebp(const std::vector<Image>& frames,
                                             const AnimationOptions& options);

}  // namespace atelier
