#pragma once
// Client-named files inside a server folder: the checks that models and environments share.
#include <filesystem>
#include <optional>
#include <string>

namespace atelier::server {

// Whether `p` (canonical) lies below `root` (canonical), not at it.
bool isInside(const std::filesystem::path& root, const std::filesystem::path& p);

// Changes when the file changes: its size and modification time.
std::string fileVersion(const std::filesystem::path& file);

// Whether a client's relative id may name a file: not empty, at most 1024 bytes, not absolute,
// no backslash or NUL, and no empty, "." or ".." part or hidden one (".name").
bool isSafeId(const std::string& id);

// The regular file that the relative id names below `root`, canonical; nullopt for an id that
// is not isSafeId, leaves `root` through a symlink, or names no regular file.
std::optional<std::filesystem::path> fileInside(const std::filesystem::path& root,
                                                const std::string& id);

}  // namespace atelier::server
