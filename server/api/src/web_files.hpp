#pragma once
// The web client's files (web/) and docs/openapi.json, embedded at build time.
#include <string_view>
#include <vector>

namespace atelier::server::web {
std::string_view find(std::string_view name);
std::vector<std::string_view> names();
}  // namespace atelier::server::web
