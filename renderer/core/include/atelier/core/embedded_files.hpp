#pragma once
// Files embedded at build time (cmake/EmbedShaders.cmake): GLSL from shaders/, presets from
// styles/.
#include <string_view>
#include <vector>

namespace atelier::shaders {
// The text of shaders/<name> (e.g. "phong.frag"); empty when there is no such file.
std::string_view find(std::string_view name);
std::vector<std::string_view> names();
}  // namespace atelier::shaders

namespace atelier::presets {
// The text of styles/<name> (e.g. "cel-thesis-3.json"); empty when there is no such file.
std::string_view find(std::string_view name);
std::vector<std::string_view> names();
}  // namespace atelier::presets
