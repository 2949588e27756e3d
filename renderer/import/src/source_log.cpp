#include "source_log.hpp"

#include "atelier/core/source_files.hpp"

namespace atelier {

namespace fs = std::filesystem;

namespace {

fs::path canonicalOf(const fs::path& file) {
  std::error_code ec;
  fs::path real = fs::weakly_canonical(fs::absolute(file, ec), ec);
  return ec ? fs::absolute(file, ec).lexically_normal() : real;
}

}  // namespace

SourceLog::SourceLog(const fs::path& modelFile)
    : model_(canonicalOf(modelFile)), dir_(model_.parent_path()) {}

void SourceLog::add(const fs::path& file, bool found) {
  if (file.empty()) return;
  fs::path real = canonicalOf(file);
  if (real == model_) return;
  auto it = files_.find(real);
  if (it != files_.end()) {
    it->second = it->second || found;
    return;
  }
  if (files_.size() < kMaxFiles) files_.emplace(std::move(real), found);
}

std::vector<SourceFile> SourceLog::sources() const {
  std::vector<SourceFile> out;
  out.reserve(files_.size() + 1);
  out.push_back(readSource(dir_, model_));
  for (const auto& [file, found] : files_) {
    SourceFile s = readSource(dir_, file);
    // Looked for and missed: it stays missing in the key even if it appeared meanwhile, so
    // that the next look sees a change and imports again.
    if (!found) s = SourceFile{s.path, false, 0, 0, {}};
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace atelier
