#pragma once
// A Scene as one flat, versioned byte string and back: how an importer running in another
// (sandboxed) process hands its result to the server. The reader trusts nothing: every count,
// index, size and number is checked before it is used.
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

#include "atelier/core/scene.hpp"

namespace atelier {

// Bounds the reader enforces beyond the blob's own consistency.
struct SceneBlobLimits {
  std::size_t maxBytes = std::size_t{8} << 30;  // the whole blob
  std::size_t maxTriangles = 0;                 // drawn triangles; 0 = unlimited
  int maxTextureSide = 16384;
};

// The scene in the blob format (scene_blob.cpp's kVersion). Never fails for a scene loadScene
// produced.
std::string serializeScene(const Scene& scene);

// The scene a blob holds, with a new Scene::id. Throws Error(kInvalidModel, "the importer's
// result is corrupt: ...") for a wrong magic or version, a truncated or oversized blob,
// trailing bytes, counts that exceed what is left, indices out of range (vertex, mesh,
// material, texture), a texture whose bytes are not width x height x 4, non-finite vertex
// positions or bounds, an animation summary out of its bounds (clip count, name, duration),
// or more triangles than the limit.
std::shared_ptr<const Scene> deserializeScene(std::string_view blob,
                                              const SceneBlobLimits& limits = {});

}  // namespace atelier
