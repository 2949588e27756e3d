#pragma once
// SHA-256 (OpenSSL) as lowercase hex: cache keys, ETags, content-addressed uploads, and the
// content key of a model's files.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace atelier {

// The digest of `data`. Throws std::runtime_error only if OpenSSL itself fails.
std::string sha256Hex(std::string_view data);

// The digest of a file's bytes, read in chunks (never held whole); nullopt when the file
// cannot be opened or read.
std::optional<std::string> sha256OfFile(const std::filesystem::path& file);

}  // namespace atelier
