#pragma once
// Zip archives made in memory for upload tests (libarchive's writer): the names are written
// as given, so tests can build hostile archives ("../x", absolute paths, bombs).
#include <string>
#include <utility>
#include <vector>

namespace atelier::test {

// A .zip of `entries` (name, bytes), deflated, then `links` (name, target) as symlink entries.
std::string makeZip(const std::vector<std::pair<std::string, std::string>>& entries,
                    const std::vector<std::pair<std::string, std::string>>& links = {});

}  // namespace atelier::test
