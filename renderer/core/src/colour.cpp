#include "atelier/core/colour.hpp"

#include "atelier/core/hex_digit.hpp"

namespace atelier {

std::optional<glm::vec3> parseHexColour(std::string_view text) {
  const bool shortForm = text.size() == 4, longForm = text.size() == 7;
  if (text.empty() || text[0] != '#' || !(shortForm || longForm)) return std::nullopt;
  int channel[3];
  for (int i = 0; i < 3; ++i) {
    const int hi = hexDigitValue(text[1 + (longForm ? 2 * i : i)]);
    const int lo = longForm ? hexDigitValue(text[2 + 2 * i]) : hi;
    if (hi < 0 || lo < 0) return std::nullopt;
    channel[i] = hi * 16 + lo;
  }
  return glm::vec3(channel[0], channel[1], channel[2]) / 255.0f;
}

}  // namespace atelier
