#pragma once
// `atelier batch --config FILE`: every flag of the command in a file, TOML (CLI11's own
// reader: `styles = "cel,pencil"`, `models = ["a/*.glb", "b/"]`, `json = true`, optionally
// under `[batch]`) or JSON (the same long names as keys), told apart by the file's first
// character. Flags given on the command line win over the file's.
#include <string>

#include <CLI/CLI.hpp>

namespace atelier::cli {

// Sets each option of `cmd` that the command line left out from `file`. Throws
// Error(kInvalidArgument, "config") naming the file and what is wrong: unreadable, neither
// TOML nor a JSON object, an unknown flag, a value that is not a string, number, boolean or a
// list of them, or one the flag refuses.
void applyConfigFile(CLI::App& cmd, const std::string& file);

}  // namespace atelier::cli
