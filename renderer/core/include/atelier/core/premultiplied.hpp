#pragma once
// Premultiplied RGBA as GL draws it to the straight-alpha, top-row-first Image PNG wants
// (GL-free: atelier_core, unit-tested).
#include <cstdint>

#include "atelier/core/image.hpp"
#include "atelier/core/render_job.hpp"

namespace atelier {

// `premultiplied` is bottom row first as GL returns it. Over an opaque background the colour
// is composited over it; over a transparent one, colour is divided by coverage so
// anti-aliased edges keep their colour.
Image convertPremultiplied(const std::uint8_t* premultiplied, int width, int height,
                           const Background& background);

}  // namespace atelier
