// The scene blob reader (what an importer process sends back): any bytes, checked completely.
#include <cstdint>
#include <string_view>

#include "atelier/core/error.hpp"
#include "atelier/core/scene_blob.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    atelier::SceneBlobLimits limits;
    limits.maxTriangles = 1'000'000;
    const auto scene = atelier::deserializeScene(
        std::string_view(reinterpret_cast<const char*>(data), size), limits);
    for (const atelier::Mesh& m : scene->meshes)
      for (std::uint32_t i : m.indices)
        if (i >= m.vertices.size()) __builtin_trap();  // the reader let a bad index through
  } catch (const atelier::Error&) {
  }
  return 0;
}
