#pragma once
// The files one import opened or looked for (through Assimp's IOSystem and our texture reads):
// they become Scene::sources, hashed, so that caches key a model by everything it reads.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "atelier/core/scene.hpp"

namespace atelier {

class SourceLog {
 public:
  explicit SourceLog(const std::filesystem::path& modelFile);

  // A file read / a file looked for and not there. The model file itself is left out (it is
  // always first); past kMaxFiles further files are ignored (a hostile model naming millions
  // of textures must not grow this without bound).
  void opened(const std::filesystem::path& file) { add(file, true); }
  void missed(const std::filesystem::path& file) { add(file, false); }

  // The model file, then the others by path, each read again and hashed now.
  std::vector<SourceFile> sources() const;

  static constexpr std::size_t kMaxFiles = 1024;

 private:
  void add(const std::filesystem::path& file, bool found);
  std::filesystem::path model_, dir_;
  std::map<std::filesystem::path, bool> files_;  // canonical path -> found (found wins)
};

}  // namespace atelier
