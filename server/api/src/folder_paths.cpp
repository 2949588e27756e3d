#include "folder_paths.hpp"

namespace atelier::server {

namespace fs = std::filesystem;

bool isInside(const fs::path& root, const fs::path& p) {
  const fs::path rel = p.lexically_relative(root);
  return !rel.empty() && *rel.begin() != "..";
}

std::string fileVersion(const fs::path& file) {
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  const auto time = fs::last_write_time(file, ec).time_since_epoch().count();
  return std::to_string(size) + "-" + std::to_string(time);
}

bool isSafeId(const std::string& id) {
  if (id.empty() || id.size() > 1024 || id[0] == '/' || id.find('\\') != std::string::npos ||
      id.find('\0') != std::string::npos)
    return false;
  for (const auto& part : fs::path(id))
    if (part.empty() || part.string()[0] == '.') return false;  // "..", ".", hidden files
  return true;
}

std::optional<fs::path> fileInside(const fs::path& root, const std::string& id) {
  if (!isSafeId(id)) return std::nullopt;
  std::error_code ec;
  const fs::path real = fs::canonical(root / fs::path(id), ec);
  if (ec || !isInside(root, real) || !fs::is_regular_file(real, ec)) return std::nullopt;
  return real;
}

}  // namespace atelier::server
