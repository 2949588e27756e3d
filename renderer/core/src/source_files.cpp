#include "atelier/core/source_files.hpp"

#include <chrono>

#include "atelier/core/sha256.hpp"

namespace atelier {

namespace fs = std::filesystem;

namespace {

// Size and modification time of a regular file; false when it is not one (or is gone).
bool statFile(const fs::path& file, std::uint64_t& bytes, std::int64_t& mtimeNs) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  bytes = fs::file_size(file, ec);
  if (ec) return false;
  const auto time = fs::last_write_time(file, ec);
  if (ec) return false;
  // Unix time in nanoseconds (file_clock's own epoch is not 1970): sidecars are read by people.
  mtimeNs = std::chrono::duration_cast<std::chrono::nanoseconds>(
                std::chrono::file_clock::to_sys(time).time_since_epoch())
                .count();
  return true;
}

fs::path onDisk(const fs::path& modelFile, const std::vector<SourceFile>& sources, std::size_t i) {
  return i == 0 ? modelFile : modelFile.parent_path() / fs::path(sources[i].path);
}

}  // namespace

std::string contentKeyOf(const std::vector<SourceFile>& sources) {
  std::string text = "atelier-model-content-1\n";
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const SourceFile& s = sources[i];
    text += (i == 0 ? std::string() : s.path) + '\t' + (s.found ? s.sha256 : "-") + '\n';
  }
  return sha256Hex(text);
}

SourceFile readSource(const fs::path& modelDir, const fs::path& file) {
  SourceFile s;
  s.path = file.lexically_relative(modelDir).generic_string();
  if (s.path.empty()) s.path = file.filename().generic_string();
  if (!statFile(file, s.bytes, s.mtimeNs)) return s;
  if (auto digest = sha256OfFile(file)) {
    s.found = true;
    s.sha256 = std::move(*digest);
  }
  return s;
}

std::vector<SourceFile> currentSources(const fs::path& modelFile,
                                       const std::vector<SourceFile>& recorded) {
  std::vector<SourceFile> now = recorded;
  for (std::size_t i = 0; i < now.size(); ++i) {
    SourceFile& s = now[i];
    const fs::path file = onDisk(modelFile, recorded, i);
    std::uint64_t bytes = 0;
    std::int64_t mtime = 0;
    const bool exists = statFile(file, bytes, mtime);
    if (exists && s.found && bytes == s.bytes && mtime == s.mtimeNs) continue;
    s.found = false;
    s.sha256.clear();
    s.bytes = bytes;
    s.mtimeNs = mtime;
    if (exists)
      if (auto digest = sha256OfFile(file)) {
        s.found = true;
        s.sha256 = std::move(*digest);
      }
  }
  return now;
}

bool sourcesUnchanged(const fs::path& modelFile, const std::vector<SourceFile>& recorded) {
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    std::uint64_t bytes = 0;
    std::int64_t mtime = 0;
    const bool exists = statFile(onDisk(modelFile, recorded, i), bytes, mtime);
    if (exists != recorded[i].found) return false;
    if (exists && (bytes != recorded[i].bytes || mtime != recorded[i].mtimeNs)) return false;
  }
  return true;
}

}  // namespace atelier
