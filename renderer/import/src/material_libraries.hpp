#pragma once
// The material libraries an OBJ file names (`mtllib a.mtl b.mtl`) that are not beside it:
// Assimp imports such a file silently with grey default materials.
#include <filesystem>
#include <string>
#include <vector>

namespace atelier {

// Names from `mtllib` lines of `objFile` (read up to its first 64 MiB) that do not exist
// relative to its folder, in file order, each once. Empty when the file cannot be read.
std::vector<std::string> missingMaterialLibraries(const std::filesystem::path& objFile);

}  // namespace atelier
