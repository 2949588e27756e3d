#pragma once
// A model's content key: what caches and batch resume compare instead of paths and dates. It
// covers the bytes of every file the import read (the model, its buffers, .mtl, textures) and
// the companions it looked for and missed, so adding a missing texture changes it too.
#include <filesystem>
#include <string>
#include <vector>

#include "atelier/core/scene.hpp"

namespace atelier {

// A digest of the sources: the model file's bytes (not its name: a renamed or moved copy has
// the same key), each companion's path relative to it and its bytes, or that it is missing.
std::string contentKeyOf(const std::vector<SourceFile>& sources);

// `file` as a source relative to `modelDir` (both absolute or both relative to one folder):
// size, modification time and SHA-256 of its bytes when it can be read, else missing.
SourceFile readSource(const std::filesystem::path& modelDir, const std::filesystem::path& file);

// The recorded sources as they are on disk now, the first being `modelFile` itself and the
// others taken relative to its folder: a file whose size and modification time are as
// recorded keeps its recorded digest (as git's index and make trust dates), others are read
// and hashed again. Same order, same paths.
std::vector<SourceFile> currentSources(const std::filesystem::path& modelFile,
                                       const std::vector<SourceFile>& recorded);

// True when each source still has its recorded size and modification time (found ones) or is
// still absent (missing ones): a stat per file, nothing read.
bool sourcesUnchanged(const std::filesystem::path& modelFile,
                      const std::vector<SourceFile>& recorded);

}  // namespace atelier
