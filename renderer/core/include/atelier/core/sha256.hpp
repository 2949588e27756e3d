#pragma once
// SHA-256 (OpenSSL) as lowercase hex: cache keys, ETags, content-addressed uploads.
#include <string>
#include <string_view>

namespace atelier::server {

std::string sha256Hex(std::string_view data);

}  // namespace atelier::server
