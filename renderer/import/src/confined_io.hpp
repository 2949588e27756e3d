#pragma once
// Assimp's file access confined to one directory tree: a model names its companions (a glTF's
// buffers, an OBJ's .mtl, an X3D's inlines) by paths the model's author chose, and an absolute
// or "../" path must not read a file of the server's. This holds in-process and on kernels
// without Landlock; the import sandbox adds Landlock on top where the kernel has it.
#include <assimp/DefaultIOSystem.h>

#include <filesystem>

namespace atelier {

class ConfinedIOSystem : public Assimp::DefaultIOSystem {
 public:
  // `root` must exist; every path is resolved (symlinks too) and must stay below it.
  explicit ConfinedIOSystem(const std::filesystem::path& root);

  // False for paths outside the root, as if they did not exist.
  bool Exists(const char* file) const override;
  // nullptr (Assimp's "cannot open") for paths outside the root and for any mode but reading.
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override;

  // True when `file`, resolved, lies below the root (exposed for tests).
  bool allows(const char* file) const;

 private:
  std::filesystem::path root_;
};

}  // namespace atelier
