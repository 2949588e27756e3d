#pragma once
// The passes' images from what the GPU gives back (GL-free, so tested without a context): the
// single-sample passes' draw (normal + view depth, ids, coverage) and the beauty's coverage.
#include <array>
#include <cstdint>
#include <vector>

#include "atelier/core/render_passes.hpp"
#include "atelier/core/scene.hpp"

namespace atelier {

// What one frame's read backs hold, each width x height RGBA8, bottom row first (GL's order):
// aov.frag's two targets (null when only the mask is asked for) and the beauty's coverage.
struct PassBuffers {
  int width = 0, height = 0;
  const std::uint8_t* normalCover = nullptr;  // normal * 0.5 + 0.5, 255 where a surface is
  const std::uint8_t* depthIds = nullptr;     // 16-bit depth (r high, g low), object, material
  const std::uint8_t* beautyCover = nullptr;  // the beauty's scene colour: alpha = coverage
  double nearPlane = 0, farPlane = 1;         // view depths the 16-bit depth spans
};

// The passes of `mask`, in passesOf order. Depth: 0 where no surface, else 1 + the view depth
// (along the view axis) between the near and far plane scaled to 65534 (near and far in model
// units in its text). Normal: view space (+x right, +y up, +z towards the camera) as
// n * 0.5 + 0.5. Id and material: a colour per value, legend (JSON) in the text.
std::vector<PassImage> assemblePasses(unsigned mask, const PassBuffers& buffers,
                                      const Scene& scene);

// The colour of id value `v` (1-255) in the id and material passes; 0 is black (no surface).
std::array<std::uint8_t, 3> idColour(int v);

}  // namespace atelier
