#pragma once
// Reading the rendered image back from GL into an Image.
#include "atelier/core/image.hpp"
#include "atelier/core/render_job.hpp"

namespace atelier {

// Reads the bound read framebuffer (premultiplied colour: drawn over a transparent clear) and
// returns it top row first, either composited over an opaque background or, when transparent,
// with straight alpha (colour divided by coverage so anti-aliased edges keep their colour).
Image readBack(int width, int height, const Background& background);
// (The per-pixel conversion: convertPremultiplied, premultiplied.hpp.)

}  // namespace atelier
