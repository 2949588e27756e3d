#include "confined_io.hpp"

#include <cstring>

#include "source_log.hpp"

namespace atelier {

namespace fs = std::filesystem;

ConfinedIOSystem::ConfinedIOSystem(const fs::path& root, SourceLog* log)
    : confined_(!root.empty()), log_(log) {
  if (!confined_) return;
  std::error_code ec;
  root_ = fs::canonical(root, ec);
  if (ec) root_.clear();  // nothing is allowed
}

bool ConfinedIOSystem::allows(const char* file) const {
  if (!file || !*file) return false;
  if (!confined_) return true;
  if (root_.empty()) return false;
  std::error_code ec;
  // weakly_canonical resolves symlinks of the part that exists: a link out is seen as out.
  const fs::path real = fs::weakly_canonical(fs::absolute(file, ec), ec);
  if (ec) return false;
  const fs::path rel = real.lexically_relative(root_);
  return !rel.empty() && *rel.begin() != ".." && !rel.is_absolute();
}

bool ConfinedIOSystem::Exists(const char* file) const {
  // Not logged: Assimp's OBJ reader probes prefixes of paths ("work/ma", "build/te") before it
  // opens the one it means; the Open that follows is what the model reads or misses.
  return allows(file) && Assimp::DefaultIOSystem::Exists(file);
}

Assimp::IOStream* ConfinedIOSystem::Open(const char* file, const char* mode) {
  // Outside the root is never logged: what lies there cannot change a model.
  if (!mode || std::strpbrk(mode, "wa+") || !allows(file)) return nullptr;
  Assimp::IOStream* stream = Assimp::DefaultIOSystem::Open(file, "rb");
  if (log_) stream ? log_->opened(file) : log_->missed(file);
  return stream;
}

}  // namespace atelier
