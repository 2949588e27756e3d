#pragma once
// The colour space every image of ours is in, said inside the file where the format allows:
// PNG has its sRGB chunk (png_codec.cpp); WebP and JPEG carry an ICC profile, sRGB as Little
// CMS builds it (v4, 588 bytes), so that colour-managed viewers and browsers do not guess.
#include <cstdint>
#include <vector>

namespace atelier {

// The sRGB ICC profile's bytes (made once, thread-safe).
const std::vector<std::uint8_t>& srgbIccProfile();

// A still or animated WebP file with the sRGB profile added (an ICCP chunk, through libwebpmux;
// the image data is untouched). Throws Error(kInternal) when libwebpmux fails.
std::vector<std::uint8_t> withSrgbProfile(const std::uint8_t* webp, std::size_t size);

}  // namespace atelier
