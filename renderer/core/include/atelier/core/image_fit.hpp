#pragma once
// An image shrunk (never enlarged) to fit a box, keeping its aspect ratio, centred on a
// background: contact sheets of outputs of any size.
#include <array>
#include <cstdint>

#include "atelier/core/image.hpp"

namespace atelier {

// `image` scaled by the largest factor <= 1 that fits `width` x `height` (each output pixel
// the alpha-weighted mean of the source pixels it covers: no aliasing, no dark fringes), centred
// in a `width` x `height` image of `background` (straight RGBA). An empty image gives the
// background alone. Throws Error(kInvalidArgument) for a box side < 1.
Image fitImage(const Image& image, int width, int height, std::array<std::uint8_t, 4> background);

}  // namespace atelier
