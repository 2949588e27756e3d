#pragma once
// Safe resolution of texture references written in model files.
#include <filesystem>
#include <optional>
#include <string>

namespace atelier {

// Returns the file to read for `reference` (as written in a model file whose directory is
// `modelDir`), or nullopt when no such file exists inside modelDir's tree.
// Backslashes count as separators; absolute paths and paths leaving modelDir (through "..",
// or a symlink pointing out) are never followed: only their file name is looked up, first in
// modelDir, then case-insensitively in modelDir and its subfolders (a bounded search).
std::optional<std::filesystem::path> resolveTexturePath(const std::filesystem::path& modelDir,
                                                        const std::string& reference);

}  // namespace atelier
