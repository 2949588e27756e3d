#pragma once
// What Assimp 5.2 drops from glTF materials, read from the file's own JSON:
// KHR_texture_transform (Assimp's TransformUVCoords gets scale and V offsets wrong for it) and
// KHR_materials_emissive_strength (Assimp does not know it).
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "atelier/core/scene.hpp"

namespace atelier {

struct GltfTextureTransform {
  glm::vec2 offset{0.0f};
  glm::vec2 scale{1.0f};
  float rotation = 0.0f;
  int texCoord = -1;  // the extension's override of the texture's UV set; -1 = none
};

struct GltfMaterialExtras {
  std::string name;  // the material's "name": Assimp reorders materials, names match them up
  float emissiveStrength = 1.0f;
  std::array<std::optional<GltfTextureTransform>, kMapKinds> transforms;  // by MapKind
};

// .gltf or .glb (by extension, any case).
bool isGltfFile(const std::filesystem::path& file);

// Per glTF material (in the file's order, which is not always Assimp's), what it says beyond
// Assimp. Never
// throws: a file whose JSON cannot be read (or exceeds 64 MiB) gives an empty list, and
// out-of-range or non-finite values are left at their defaults.
std::vector<GltfMaterialExtras> readGltfMaterialExtras(const std::filesystem::path& file);

}  // namespace atelier
