#pragma once
// GLSL sources of shaders/, embedded at build time (cmake/EmbedShaders.cmake).
#include <string_view>

namespace atelier::shaders {

// The text of shaders/<name> (e.g. "phong.frag"); empty when there is no such file.
std::string_view find(std::string_view name);

}  // namespace atelier::shaders
