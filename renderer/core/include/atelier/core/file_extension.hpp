#pragma once
// Telling files apart by name: one spelling of "the extension, whatever its case".
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace atelier {

// A file's extension in lower case, without its dot: "dae" for duck.DAE, "" for none.
inline std::string lowerExtension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace atelier
