#pragma once
// Subcommands of the `atelier` executable. Each registers its flags on the CLI11 app and returns
// the function that runs it after parsing (returning an exit code or throwing atelier::Error).
#include <functional>

#include <CLI/CLI.hpp>

namespace atelier::cli {

using Run = std::function<int()>;

Run addRenderCommand(CLI::App& app);
Run addInfoCommand(CLI::App& app);
Run addStylesCommand(CLI::App& app);
Run addServeCommand(CLI::App& app);
Run addBatchCommand(CLI::App& app);
Run addTurntableCommand(CLI::App& app);

}  // namespace atelier::cli
