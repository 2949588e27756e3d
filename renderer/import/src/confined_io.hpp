#pragma once
// Assimp's file access confined to one directory tree: a model names its companions (a glTF's
// buffers, an OBJ's .mtl, an X3D's inlines) by paths the model's author chose, and an absolute
// or "../" path must not read a file of the server's. This holds in-process and on kernels
// without Landlock; the import sandbox adds Landlock on top where the kernel has it. It also
// tells a SourceLog each file opened or looked for inside the tree (the model's content key).
#include <assimp/DefaultIOSystem.h>

#include <filesystem>

namespace atelier {

class SourceLog;

class ConfinedIOSystem : public Assimp::DefaultIOSystem {
 public:
  // `root` empty: anywhere (the CLI's own files). Otherwise it must exist (if it does not,
  // nothing is allowed); every path is resolved (symlinks too) and must stay below it.
  // `log` (may be null) must outlive this.
  ConfinedIOSystem(const std::filesystem::path& root, SourceLog* log);

  // False for paths outside the root, as if they did not exist.
  bool Exists(const char* file) const override;
  // nullptr (Assimp's "cannot open") for paths outside the root and for any mode but reading.
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override;

  // True when `file`, resolved, lies below the root (exposed for tests).
  bool allows(const char* file) const;

 private:
  bool confined_ = false;
  std::filesystem::path root_;
  SourceLog* log_ = nullptr;
};

}  // namespace atelier
