#include "import_reasons.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>

namespace atelier {

namespace {

// Where `needle` first occurs in `text`, ignoring ASCII case; npos when it does not.
std::size_t findNoCase(std::string_view text, std::string_view needle) {
  const auto lower = [](char c) { return std::tolower(static_cast<unsigned char>(c)); };
  const auto at = std::search(text.begin(), text.end(), needle.begin(), needle.end(),
                              [&](char a, char b) { return lower(a) == lower(b); });
  return at == text.end() ? std::string_view::npos : static_cast<std::size_t>(at - text.begin());
}

bool has(std::string_view text, std::string_view needle) {
  return findNoCase(text, needle) != std::string_view::npos;
}

// The file name quoted after `marker` ("could not open referenced file \"a.bin\""), or empty.
std::string quotedAfter(const std::string& text, std::string_view marker) {
  const std::size_t at = findNoCase(text, marker);
  if (at == std::string::npos) return {};
  const std::size_t open = text.find_first_of("\"'", at + marker.size());
  if (open == std::string::npos) return {};
  const std::size_t close = text.find(text[open], open + 1);
  if (close == std::string::npos || close - open > 200) return {};
  std::string name = text.substr(open + 1, close - open - 1);
  const std::size_t slash = name.find_last_of("/\\");  // never a server's folder
  return slash == std::string::npos ? name : name.substr(slash + 1);
}

}  // namespace

std::string importFailureReason(const std::string& assimpMessage) {
  const std::string& m = assimpMessage;
  for (std::string_view marker : {"referenced file", "unable to open file", "failed to open file"})
    if (const std::string missing = quotedAfter(m, marker); !missing.empty())
      return "it needs the file '" + missing +
             "', which is not beside it (upload the files together, or as one .zip)";
  static constexpr std::array kEmpty = {"is empty",
                                        "file is too small",
                                        "too small to contain",
                                        "eof is already reached",
                                        "unexpected end of file",
                                        "unexpected eof",
                                        "end of file"};
  for (std::string_view e : kEmpty)
    if (has(m, e)) return "the file is empty or cut short";
  if (has(m, "mNumMeshes is 0") || has(m, "no meshes") || has(m, "unable to read a mesh"))
    return "it contains no meshes: there is nothing to draw";
  if (has(m, "face index") || has(m, "index out of range") || has(m, "invalid index"))
    return "its faces name vertices that the file does not have";
  if (has(m, "no suitable reader")) return "no importer reads this kind of file";
  return "it is corrupt, truncated or not in the format its name says";
}

}  // namespace atelier
