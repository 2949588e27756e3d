#pragma once
// The one parser of colours as clients write them (backgrounds, style parameters).
#include <optional>
#include <string_view>

#include <glm/glm.hpp>

namespace atelier {

// "#rrggbb" or "#rgb" (hex digits, either case) as sRGB 0-1; nothing for anything else.
std::optional<glm::vec3> parseHexColour(std::string_view text);

}  // namespace atelier
