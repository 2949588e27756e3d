#pragma once
// Model files into Scenes with Assimp: the one place the renderer reads a client's bytes. Its
// own library, so that only what imports links Assimp (the GL renderer and the HTTP side do
// not).
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

#include "atelier/core/scene.hpp"

namespace atelier {

struct ImportOptions {
  // Refuse models with more triangles than this (drawn, instances counted). 0 = unlimited.
  std::size_t maxTriangles = 0;
  // Heap the import may hold (Assimp's data and ours). 0 = automatic: 64x the file size,
  // at least 1 GiB and at most 8 GiB. Corrupt files that declare billions of elements fail
  // with kInvalidModel instead of exhausting memory.
  std::size_t maxMemoryBytes = 0;
  // How messages name the model ("uploads/ab12/x.obj"); empty = the file's path. A server
  // sets it so that no error shows a client where its files live.
  std::string displayName;
  // The directory tree the importer may open files in (the model's buffers, .mtl, inlines);
  // a reference outside it, absolute or "../" or through a symlink, is as if missing. Empty =
  // anywhere (the CLI's own files). A server always sets it: a client's model must not read
  // the server's files.
  std::filesystem::path readRoot;
  // Textures are halved until no side exceeds this (no output is larger: 4096 is the server's
  // largest side), and until all of a model's textures together hold at most maxTexturePixels
  // (each file decoded once, however it is spelt); a texture that does not fit in what is left
  // is dropped with a warning. Both say how much memory a model's textures may take: 4096x4096
  // RGBA is 64 MiB.
  int maxTextureSide = 4096;
  std::size_t maxTexturePixels = std::size_t{64} << 20;
};

// True when `file`'s extension is one Assimp imports (case-insensitive), leaving out files
// that are only ever a model's companions (.bin, .png, .jpg, .mtl, .txt, .json). Thread-safe.
bool isModelFile(const std::filesystem::path& file);

// Imports a model file with Assimp: triangulates, generates smooth normals where missing, bakes
// the node hierarchy into instances, converts to Y-up, loads textures (files inside the model's
// directory tree, or embedded), and computes the bounds.
// Throws Error(kInvalidModel) with a one-line reason when the file is missing, unreadable,
// malformed, has no triangles or needs more than maxMemoryBytes, and Error(kLimitExceeded)
// when it has more than maxTriangles. Missing textures are
// warnings, not errors.
std::shared_ptr<const Scene> loadScene(const std::filesystem::path& file,
                                       const ImportOptions& options = {});

}  // namespace atelier
