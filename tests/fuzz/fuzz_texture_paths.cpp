// Texture references as model files write them: whatever the reference, the file found (if
// any) lies inside the model's directory tree.
#include <cstdint>
#include <filesystem>
#include <string>

#include "texture_paths.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path root = fs::canonical(ATELIER_SOURCE_DIR "/samples");
  const std::string reference(reinterpret_cast<const char*>(data), size);
  const auto found = atelier::resolveTexturePath(root, reference);
  if (found) {
    const fs::path real = fs::canonical(*found);
    const fs::path rel = real.lexically_relative(root);
    if (rel.empty() || *rel.begin() == "..") __builtin_trap();  // a file outside the tree
  }
  return 0;
}
