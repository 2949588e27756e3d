#include "texture_paths.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>

namespace atelier {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxSearchEntries = 20000;  // bounds the case-insensitive search in big trees
constexpr int kMaxSearchDepth = 4;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// %20-style escapes, as glTF URIs use them.
std::string percentDecode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

bool isInside(const fs::path& root, const fs::path& p) {
  const fs::path rel = p.lexically_relative(root);
  return !rel.empty() && *rel.begin() != ".." && !rel.is_absolute();
}

// The canonical file if `candidate` is a regular file inside root (symlinks resolved).
std::optional<fs::path> acceptIfInside(const fs::path& root, const fs::path& candidate) {
  std::error_code ec;
  const fs::path real = fs::canonical(candidate, ec);
  if (ec || !fs::is_regular_file(real, ec) || !isInside(root, real)) return std::nullopt;
  return real;
}

bool looksAbsolute(const std::string& ref) {
  return (!ref.empty() && ref[0] == '/') ||
         (ref.size() > 2 && std::isalpha(static_cast<unsigned char>(ref[0])) && ref[1] == ':');
}

}  // namespace

std::optional<fs::path> resolveTexturePath(const fs::path& modelDir, const std::string& reference) {
  std::error_code ec;
  const fs::path root = fs::canonical(modelDir.empty() ? fs::path(".") : modelDir, ec);
  if (ec) return std::nullopt;

  std::string ref = reference;
  std::replace(ref.begin(), ref.end(), '\\', '/');
  if (ref.rfind("file://", 0) == 0) ref = ref.substr(7);
  if (ref.empty()) return std::nullopt;

  for (const std::string& variant : {ref, percentDecode(ref)}) {
    if (!looksAbsolute(variant))
      if (auto p = acceptIfInside(root, root / fs::path(variant).lexically_normal())) return p;
  }

  // Fall back to the bare file name: models made on another machine often carry absolute or
  // out-of-tree paths to textures that were copied next to them.
  const std::string name = fs::path(ref).filename().string();
  if (name.empty() || name == "." || name == "..") return std::nullopt;
  if (auto p = acceptIfInside(root, root / name)) return p;

  const std::string wanted = lower(name), wantedDecoded = lower(percentDecode(name));
  int seen = 0;
  for (auto it = fs::recursive_directory_iterator(
           root, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (++seen > kMaxSearchEntries) break;
    if (it.depth() >= kMaxSearchDepth) it.disable_recursion_pending();
    const std::string candidate = lower(it->path().filename().string());
    if (candidate == wanted || candidate == wantedDecoded)
      if (auto p = acceptIfInside(root, it->path())) return p;
  }
  return std::nullopt;
}

}  // namespace atelier
