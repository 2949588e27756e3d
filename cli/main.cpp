// `atelier`: render models in artistic styles from the command line.
#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "atelier/core/version.hpp"
#include "atelier/importers/import_worker.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"

namespace {

// glibc gives each new thread its own malloc arena, up to 8 a core, and an arena keeps what was
// freed in it. A batch imports each model on a fresh thread, so its resident memory grew from 385
// to 600 MB over 1,000 models (bench/batch_rss_curve.sh); with two arenas it stays at 260-285 MB.
// MALLOC_ARENA_MAX in the environment still wins.
void limitMallocArenas() {
  if (std::getenv("MALLOC_ARENA_MAX") == nullptr) mallopt(M_ARENA_MAX, 2);
}

}  // namespace

static int runCommand(int argc, char** argv) {
  using namespace atelier::cli;
  limitMallocArenas();
  // The server's sandboxed importer (engine/importers/): not a user command.
  if (argc == 2 && std::string(argv[1]) == "import-worker")
    return atelier::engine::runImportWorker();
  CLI::App app{"Atelier: renders 3D models into PNG images in artistic styles."};
  app.name("atelier");
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", std::string("atelier ") + atelier::kVersion);
  const Run render = addRenderCommand(app);
  const Run info = addInfoCommand(app);
  const Run styles = addStylesCommand(app);
  const Run serve = addServeCommand(app);
  const Run batch = addBatchCommand(app);
  const Run turntable = addTurntableCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return kExitOk;
  } catch (const CLI::CallForVersion&) {
    std::printf("atelier %s\n", atelier::kVersion);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "atelier: error: %s (see atelier --help)\n", e.what());
    return kExitUsage;
  }
  try {
    if (app.got_subcommand("render")) {
      const int rc = render();
      // The image is written; skip tearing down Mesa, LLVM and the heap, which the kernel
      // reclaims anyway (~5 ms of a ~200 ms cold render).
      std::fflush(nullptr);
      std::_Exit(rc);
    }
    if (app.got_subcommand("styles")) return styles();
    if (app.got_subcommand("serve")) return serve();
    if (app.got_subcommand("batch")) return batch();
    if (app.got_subcommand("turntable")) return turntable();
    return info();
  } catch (const atelier::Error& e) {
    // The CLI's users are the files' authors and pipelines: the importer's own words too.
    if (e.detail().empty())
      std::fprintf(stderr, "atelier: error: %s\n", e.what());
    else
      std::fprintf(stderr, "atelier: error: %s (importer: %s)\n", e.what(), e.detail().c_str());
    return exitCodeFor(e.code());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "atelier: error: out of memory\n");
    return kExitLimit;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "atelier: internal error: %s\n", e.what());
    return kExitInternal;
  }
}

// Nothing escapes main: a failure before or outside a command (building the flags) is an
// internal error line and exit status 1, like one inside it.
int main(int argc, char** argv) {
  try {
    return runCommand(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "atelier: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "atelier: internal error\n");
  }
  return atelier::cli::kExitInternal;
}
