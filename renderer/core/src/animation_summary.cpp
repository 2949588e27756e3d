#include "atelier/core/animation_summary.hpp"

namespace atelier {

std::string printableName(const std::string& name, std::size_t maxBytes) {
  std::string out = name.substr(0, maxBytes);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto c = static_cast<unsigned char>(out[i]);
    const bool c1Lead = c == 0xc2 && (i + 1 == out.size() ||  // a sequence the cut split
                                      (static_cast<unsigned char>(out[i + 1]) >= 0x80 &&
                                       static_cast<unsigned char>(out[i + 1]) <= 0x9f));
    if (c1Lead && i + 1 < out.size())
      out.replace(i, 2, "?");  // U+0080-U+009F: C1 controls (CSI among them)
    else if (c < 0x20 || c == 0x7f || c1Lead)
      out[i] = '?';
  }
  return out;
}

bool isPrintableName(const std::string& name, std::size_t maxBytes) {
  return printableName(name, maxBytes) == name;
}

}  // namespace atelier
