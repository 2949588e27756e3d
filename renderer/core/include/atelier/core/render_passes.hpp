#pragma once
// Passes (AOVs): the images a render makes beside its beauty image, for pipelines that
// composite, mask or segment: view depth, view-space normals, the coverage mask, and object
// and material ids as colour maps. All come from one extra single-sample draw of the scene
// (the mask from the beauty's own coverage), so they line up with the beauty pixel for pixel.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace atelier {

enum RenderPass : unsigned {
  kPassDepth = 1,     // 16-bit grey: linear view distance between the near and far surface
  kPassNormal = 2,    // 8-bit RGB: view-space normal * 0.5 + 0.5; black where no surface
  kPassMask = 4,      // 8-bit grey: the beauty's coverage (anti-aliased)
  kPassId = 8,        // 8-bit palette: the index is the object (instance) value, legend in the file
  kPassMaterial = 16  // 8-bit palette: the index is the material value, legend in the file
};
inline constexpr unsigned kAllPasses = 31;

// "depth", "normal", "mask", "id", "material".
const char* passName(RenderPass pass);
// Every pass in `mask`, in the order above.
std::vector<RenderPass> passesOf(unsigned mask);
// A comma list of pass names ("beauty" is allowed and means the image itself: no bit). Throws
// Error(kInvalidArgument, field) naming the accepted names for anything else.
unsigned passesNamed(const std::string& list, const std::string& field = "passes");

// One pass as it is read back: rows top first, `channels` of `bitDepth` bits each (16-bit
// samples big-endian, as PNG stores them), and what a reader needs to use it (PNG text chunks:
// the depth's near and far, the ids' legend as JSON). With a palette (the id maps), the one
// 8-bit channel is an index into it: the value itself, shown as its colour.
struct PassImage {
  RenderPass pass = kPassDepth;
  int width = 0, height = 0;
  int channels = 1;
  int bitDepth = 8;
  std::vector<std::uint8_t> data;
  std::vector<std::array<std::uint8_t, 3>> palette;  // RGB per index; empty: grey or RGB
  std::vector<std::pair<std::string, std::string>> text;
};

}  // namespace atelier
