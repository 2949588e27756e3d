// `atelier batch`: many models x styles x views (or a JSON Lines manifest) in one process.
#include <unistd.h>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "atelier/core/error.hpp"
#include "atelier/core/render_job.hpp"
#include "atelier/import/scene_import.hpp"
#include "batch/batch_config.hpp"
#include "batch/batch_outputs.hpp"
#include "batch/batch_plan.hpp"
#include "batch/batch_runner.hpp"
#include "batch/batch_watch.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "job_flags.hpp"
#include "split_list.hpp"

namespace atelier::cli {

namespace {

std::atomic<bool> gStop{false};

// First SIGINT/SIGTERM: finish the images in flight and stop; a second: exit at once.
void onSignal(int) {
  if (gStop.exchange(true)) std::_Exit(kExitInterrupted);
  static const char msg[] = "atelier batch: stopping after the images in flight (again: at once)\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
}

struct BatchOptions {
  std::string manifest;
  batch::CartesianSpec spec;
  std::string styles, views;
  JobFlags job;  // size, camera, light, background, samples, seed, parameters: every job's
  batch::RunOptions run;
  std::string shard;  // "K/N", K in [1, N]
  bool dryRun = false;
  std::string index, contactSheet;  // files written after the run
  std::string config;
  bool watch = false;
  int watchQuietMs = 300;
  int shardIndex = -1, shardCount = 0;
};

// The shard to run: --shard K/N, else --shard-index/--shard-count, else JOB_COMPLETION_INDEX
// (a Kubernetes Indexed Job) with --shard-count; {0, 1} = everything.
std::pair<int, int> shardOf(const BatchOptions& o) {
  int k = 0, n = 1;
  if (!o.shard.empty()) {
    // K/N counts from 1 (1/3 to 3/3), as Playwright, Jest and Vitest do; --shard-index and
    // JOB_COMPLETION_INDEX count from 0, as Kubernetes does.
    const auto slash = o.shard.find('/');
    try {
      if (slash == std::string::npos) throw std::invalid_argument("no slash");
      std::size_t used = 0;
      k = std::stoi(o.shard.substr(0, slash), &used);
      if (used != slash) throw std::invalid_argument("junk");
      n = std::stoi(o.shard.substr(slash + 1), &used);
      if (used != o.shard.size() - slash - 1) throw std::invalid_argument("junk");
    } catch (const std::exception&) {
      throw Error(ErrorCode::kInvalidArgument, "--shard must be K/N, got '" + o.shard + "'",
                  "shard");
    }
    if (n < 1 || k < 1 || k > n)
      throw Error(ErrorCode::kInvalidArgument,
                  "--shard K/N counts from 1 (1/" + std::to_string(std::max(n, 1)) + " to " +
                      std::to_string(std::max(n, 1)) + "/" + std::to_string(std::max(n, 1)) +
                      "), got '" + o.shard + "' (--shard-index counts from 0)",
                  "shard");
    --k;
  } else if (o.shardCount > 0) {
    n = o.shardCount;
    k = o.shardIndex;
    if (k < 0) {
      const char* env = std::getenv("JOB_COMPLETION_INDEX");
      if (!env)
        throw Error(ErrorCode::kInvalidArgument,
                    "--shard-count needs --shard-index or JOB_COMPLETION_INDEX", "shard");
      k = std::atoi(env);
    }
  }
  if (n < 1 || k < 0 || k >= n)
    throw Error(ErrorCode::kInvalidArgument,
                "shard " + std::to_string(k) + " of " + std::to_string(n) +
                    ": the index must be in [0, count)",
                "shard");
  return {k, n};
}

// --dry-run: the jobs and whether each is made already, without a GL context or an import.
int dryRun(const std::vector<batch::BatchJob>& jobs, const BatchOptions& o, int k, int n) {
  const std::vector<bool> made = batch::madeAlready(jobs, o.run);
  std::size_t already = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const batch::BatchJob& b = jobs[i];
    already += made[i];
    if (o.run.json) {
      const nlohmann::json e = {{"index", b.index},
                                {"model", b.model.string()},
                                {"style", b.job.style},
                                {"view", b.view},
                                {"output", b.output.string()},
                                {"status", "planned"},
                                {"up_to_date", static_cast<bool>(made[i])}};
      std::puts(e.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    } else if (!o.run.quiet) {
      std::printf("%s%s <- %s (%s%s%s)\n", made[i] ? "[made] " : "", b.output.c_str(),
                  b.model.c_str(), b.job.style.c_str(), b.view.empty() ? "" : ", ", b.view.c_str());
    }
  }
  if (o.run.json) {
    const nlohmann::json summary = {{"summary",
                                     {{"planned", jobs.size()},
                                      {"up_to_date", already},
                                      {"to_render", jobs.size() - already},
                                      {"shard", {{"index", k}, {"count", n}}}}}};
    std::puts(summary.dump().c_str());
  } else {
    std::fprintf(stderr, "atelier: %zu job%s planned, %zu already made, %zu to render (dry run)\n",
                 jobs.size(), jobs.size() == 1 ? "" : "s", already, jobs.size() - already);
  }
  return kExitOk;
}

// The jobs of this shard, from the manifest or the globs (planned anew on every --watch run,
// so that new model files are found).
std::vector<batch::BatchJob> plan(BatchOptions& o, int k, int n) {
  std::vector<batch::BatchJob> jobs;
  if (!o.manifest.empty()) {
    if (!o.spec.modelGlobs.empty())
      throw Error(ErrorCode::kInvalidArgument, "give a manifest or --models, not both", "models");
    std::ifstream in(o.manifest);
    if (!in) throw Error(ErrorCode::kInvalidArgument, "cannot read the manifest " + o.manifest);
    jobs = batch::planManifest(in, std::filesystem::path(o.manifest).parent_path());
  } else {
    o.spec.base = jobFromFlags(o.job);
    o.spec.styles = splitList(o.styles, ',');
    o.spec.views = splitList(o.views, ',');
    o.spec.isModel = [](const std::filesystem::path& f) { return isModelFile(f); };
    batch::PlanNotes notes;
    jobs = batch::planCartesian(o.spec, &notes);
    for (const std::string& w : notes.warnings)
      std::fprintf(stderr, "atelier: warning: %s\n", w.c_str());
    if (notes.notModels > 0)
      std::fprintf(stderr, "atelier: skipped %zu matched file%s that %s not a model format\n",
                   notes.notModels, notes.notModels == 1 ? "" : "s",
                   notes.notModels == 1 ? "is" : "are");
  }
  std::vector<batch::BatchJob> mine;
  for (batch::BatchJob& b : jobs)
    if (batch::inShard(b, k, n)) mine.push_back(std::move(b));
  return mine;
}

// Renders the jobs, writes the index page and contact sheet, prints the summary.
int execute(BatchOptions& o, const std::vector<batch::BatchJob>& mine, int k, int n) {
  const batch::Summary s = batch::runBatch(mine, o.run);
  if (!o.index.empty()) batch::writeIndexPage(o.index, mine, s);
  if (!o.contactSheet.empty())
    if (const std::size_t unreadable = batch::writeContactSheet(o.contactSheet, mine, s))
      std::fprintf(stderr,
                   "atelier: warning: %zu output%s could not be read for the contact sheet\n",
                   unreadable, unreadable == 1 ? "" : "s");
  if (o.run.json) {
    const nlohmann::json summary = {{"summary",
                                     {{"total", s.total},
                                      {"done", s.done},
                                      {"skipped", s.skipped},
                                      {"failed", s.failed},
                                      {"warned", s.warned},
                                      {"interrupted", s.interrupted},
                                      {"seconds", s.seconds},
                                      {"shard", {{"index", k}, {"count", n}}}}}};
    std::puts(summary.dump().c_str());
    std::fflush(stdout);
  }
  if (s.interrupted) return kExitInterrupted;
  return s.failed > 0 ? kExitSomeFailed : kExitOk;
}

// The folders a --watch run watches: each model's, each glob's fixed part (where new models
// appear) and the manifest's.
std::vector<std::filesystem::path> watchedFolders(const BatchOptions& o,
                                                  const std::vector<batch::BatchJob>& jobs) {
  namespace fs = std::filesystem;
  std::vector<fs::path> folders;
  folders.reserve(jobs.size() + o.spec.modelGlobs.size() + 1);
  std::error_code ec;
  for (const batch::BatchJob& b : jobs)
    folders.push_back(b.model.parent_path().empty() ? fs::path(".") : b.model.parent_path());
  for (const std::string& glob : o.spec.modelGlobs) {
    fs::path fixed;
    for (const fs::path& part : fs::path(glob)) {
      if (part.string().find_first_of("*?[{") != std::string::npos) break;
      fixed /= part;
    }
    if (fixed.empty()) fixed = ".";
    folders.push_back(fs::is_directory(fixed, ec) ? fixed : fixed.parent_path());
  }
  if (!o.manifest.empty())
    folders.push_back(fs::path(o.manifest).parent_path().empty()
                          ? fs::path(".")
                          : fs::path(o.manifest).parent_path());
  return folders;
}

// What a run writes, never a reason to run again.
std::set<std::filesystem::path> ownFiles(const std::vector<batch::BatchJob>& jobs) {
  std::set<std::filesystem::path> files;
  std::error_code ec;
  const auto add = [&](const std::filesystem::path& p) {
    files.insert(std::filesystem::weakly_canonical(std::filesystem::absolute(p, ec), ec));
  };
  for (const batch::BatchJob& b : jobs) {
    add(b.output);
    add(batch::sidecarJsonOf(b.output));
    for (const auto& [pass, file] : b.passOutputs) add(file);
  }
  return files;
}

int run(BatchOptions& o) {
  const auto [k, n] = shardOf(o);
  std::vector<batch::BatchJob> jobs = plan(o, k, n);
  if (o.dryRun) return dryRun(jobs, o, k, n);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  o.run.stop = &gStop;
  if (!o.watch) return execute(o, jobs, k, n);
  // --watch: run, wait for a change, run again (resume redoes what changed) until stopped;
  // a stop while waiting ends it cleanly.
  for (;;) {
    batch::FolderWatch watch(watchedFolders(o, jobs));  // before the run: no change is missed
    const int code = execute(o, jobs, k, n);
    if (gStop) return code;
    if (!o.run.quiet)
      std::fprintf(stderr, "atelier: watching %zu folder%s for changes (Ctrl-C to stop)\n",
                   watch.folders(), watch.folders() == 1 ? "" : "s");
    if (!watch.waitForChange(o.watchQuietMs, &gStop, ownFiles(jobs))) return kExitOk;
    if (!o.run.quiet) std::fprintf(stderr, "atelier: a file changed: running again\n");
    jobs = plan(o, k, n);
  }
}

}  // namespace

Run addBatchCommand(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Render many models x styles x views (or a JSON Lines manifest) in one process");
  cmd->add_option("manifest", o->manifest,
                  "JSON Lines: one job document a line (as POST /api/v1/render) plus \"output\"");
  cmd->add_option("--models", o->spec.modelGlobs,
                  "Model files or globs ('assets/**/*.glb'; ** crosses directories)");
  cmd->add_option("--styles", o->styles, "Comma-separated styles or presets (default: phong)");
  cmd->add_option("--views", o->views,
                  "Comma-separated named views: front, back, left, right, top, bottom, iso, "
                  "iso-back (default: --azimuth/--elevation)");
  cmd->add_option("-o,--output", o->spec.outputTemplate,
                  "Output template: {model} {name} {style} {view} {azimuth} {width} {height} "
                  "{seed} {ext} {index}, {index:04} zero-pads");
  cmd->add_option("--format", o->spec.format, "png, webp or jpeg (default: the extension)");
  cmd->add_option("--quality", o->spec.quality, "WebP 0-100 lossy (default lossless); JPEG 1-100");
  o->job.size = "512x512";
  addJobFlags(cmd, o->job, "box", JobFlagScope::kEveryJob);
  cmd->add_option("--workers", o->run.workers, "Render workers, each with its own GL context")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_flag("--json", o->run.json, "One JSON event per job on stdout, then a summary");
  cmd->add_flag("-q,--quiet", o->run.quiet, "No progress on stderr");
  cmd->add_flag("--force", o->run.force, "Redo outputs whose job is unchanged");
  cmd->add_flag("--fail-fast", o->run.failFast, "Stop at the first failure");
  cmd->add_flag("--strict", o->run.strict,
                "Fail the jobs of a model that imports with warnings (a missing .mtl or texture)");
  cmd->add_option("--shard", o->shard, "K/N: this machine's share, K from 1 to N");
  cmd->add_option("--shard-index", o->shardIndex,
                  "K from 0 to N - 1 (default: JOB_COMPLETION_INDEX)");
  cmd->add_option("--shard-count", o->shardCount, "N");
  cmd->add_option("--progress-seconds", o->run.progressSeconds,
                  "Seconds between progress lines when stderr is not a terminal")
      ->capture_default_str();
  // Unattended runs import in sandboxed processes by default: an importer that hangs or
  // crashes on one file is killed at --import-timeout, and the batch goes on.
  o->run.isolate = true;
  cmd->add_flag("--isolate,!--no-isolate", o->run.isolate,
                "Import in sandboxed processes, as the server does (the default; --no-isolate: in "
                "this process, where a hanging importer stops the batch)");
  cmd->add_option("--import-timeout", o->run.importTimeoutMs,
                  "Milliseconds an isolated import may take")
      ->capture_default_str();
  cmd->add_flag("--dry-run", o->dryRun,
                "Print the jobs (with --json: events of status \"planned\") and how many are made "
                "already; render nothing");
  cmd->add_flag("--sidecar", o->run.sidecar,
                "Write NAME.json beside each output: the job, the model (format, triangles, "
                "bounds, materials, textures, warnings, files, content key), timings, version");
  cmd->add_option("--index", o->index,
                  "Write a static HTML page of every output, grouped by model, with failures "
                  "and warnings");
  cmd->add_option("--contact-sheet", o->contactSheet,
                  "Write one image (.png, .webp, .jpg) of every output, labelled");
  cmd->add_flag("--watch", o->watch,
                "After the run, watch the models' folders (inotify) and run again when a file "
                "changes: only the jobs whose model's content changed are redone");
  cmd->add_option("--watch-quiet-ms", o->watchQuietMs,
                  "With --watch: how long files must stay unchanged before the next run")
      ->check(CLI::Range(0, 60000))
      ->capture_default_str();
  cmd->add_option("--config", o->config,
                  "TOML or JSON file of this command's flags (their long names as keys); flags "
                  "on the command line win");
  return [o, cmd] {
    if (!o->config.empty()) applyConfigFile(*cmd, o->config);
    return run(*o);
  };
}

}  // namespace atelier::cli
