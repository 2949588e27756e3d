#include "material_libraries.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace atelier {

std::vector<std::string> missingMaterialLibraries(const std::filesystem::path& objFile) {
  constexpr std::size_t kMaxBytes = std::size_t{64} << 20;
  std::vector<std::string> missing;
  std::ifstream in(objFile, std::ios::binary);
  std::string line;
  std::size_t read = 0;
  while (read < kMaxBytes && std::getline(in, line)) {
    read += line.size() + 1;
    const std::size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line.compare(start, 7, "mtllib ") != 0) continue;
    // Assimp takes the rest of the line as one name (Blender writes names with spaces);
    // other tools list several names separated by spaces: missing means neither exists.
    std::string rest = line.substr(start + 7);
    while (!rest.empty() && (rest.back() == '\r' || rest.back() == ' ' || rest.back() == '\t'))
      rest.pop_back();
    rest.erase(0, rest.find_first_not_of(" \t"));
    const auto exists = [&](const std::string& name) {
      std::error_code ec;
      return std::filesystem::is_regular_file(objFile.parent_path() / name, ec);
    };
    if (rest.empty() || exists(rest)) continue;
    std::istringstream names(rest);
    bool all = true;
    for (std::string name; names >> name;) all = all && exists(name);
    if (!all && std::find(missing.begin(), missing.end(), rest) == missing.end())
      missing.push_back(rest);
  }
  return missing;
}

}  // namespace atelier
