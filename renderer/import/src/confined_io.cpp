#include "confined_io.hpp"

#include <cstring>

namespace atelier {

namespace fs = std::filesystem;

ConfinedIOSystem::ConfinedIOSystem(const fs::path& root) {
  std::error_code ec;
  root_ = fs::canonical(root, ec);
  if (ec) root_.clear();  // nothing is allowed
}

bool ConfinedIOSystem::allows(const char* file) const {
  if (!file || !*file || root_.empty()) return false;
  std::error_code ec;
  // weakly_canonical resolves symlinks of the part that exists: a link out is seen as out.
  const fs::path real = fs::weakly_canonical(fs::absolute(file, ec), ec);
  if (ec) return false;
  const fs::path rel = real.lexically_relative(root_);
  return !rel.empty() && *rel.begin() != ".." && !rel.is_absolute();
}

bool ConfinedIOSystem::Exists(const char* file) const {
  return allows(file) && Assimp::DefaultIOSystem::Exists(file);
}

Assimp::IOStream* ConfinedIOSystem::Open(const char* file, const char* mode) {
  if (!mode || std::strpbrk(mode, "wa+") || !allows(file)) return nullptr;
  return Assimp::DefaultIOSystem::Open(file, "rb");
}

}  // namespace atelier
