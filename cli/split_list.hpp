#pragma once
// "a,b,,c" -> {"a", "b", "c"}: the non-empty items between separators (style lists, view
// lists, path segments).
#include <sstream>
#include <string>
#include <vector>

namespace atelier::cli {

inline std::vector<std::string> splitList(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, separator);)
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace atelier::cli
