#pragma once
// Runs a batch plan: models imported once each (the next one while the current renders),
// every job of a model on the render pool (workers with their own EGL contexts, encoding on
// separate threads), outputs written atomically with the job's hash beside them, progress on
// stderr and, with --json, one event per job on stdout.
#include <atomic>
#include <map>
#include <string>
#include <vector>

#include "batch_plan.hpp"

namespace atelier::batch {

struct RunOptions {
  int workers = 2;
  bool force = false;     // redo outputs whose job is unchanged
  bool failFast = false;  // stop at the first failure
  bool strict = false;    // a model's import warnings (a missing .mtl or texture) fail its jobs
  bool json = false;      // one JSON event per job on stdout, a summary at the end
  bool quiet = false;     // no progress
  bool isolate = false;   // import in sandboxed processes, as the server does
  int importTimeoutMs = 10000;
  int progressSeconds = 5;  // plain progress lines when stderr is not a terminal
  std::size_t maxTriangles = 5'000'000;
  bool sidecar = false;  // NAME.json beside each output: the job, the model, timings, version
  // Set from a signal handler: finish the images in flight, start no more.
  const std::atomic<bool>* stop = nullptr;
};

// What became of one job, for the index page and the contact sheet.
struct JobOutcome {
  std::string status;  // "done", "skipped" or "failed"
  std::string error;
  std::vector<std::string> warnings;
};

struct Summary {
  std::size_t total = 0, done = 0, skipped = 0, failed = 0;
  std::size_t warned = 0;  // jobs whose model imported with warnings (done or, with strict, failed)
  bool interrupted = false;
  double seconds = 0;
  std::map<std::size_t, JobOutcome> jobs;  // by BatchJob::index; jobs never reached are absent
};

// Whether each job's output exists, made by the same job (jobHash) from a model of the same
// content (the sidecar's files, stat'ed and re-hashed where their size or date changed, once
// per model), with its NAME.json when options.sidecar: what a run would skip. All false with
// options.force. Fills `hashes` with each job's hash when given.
std::vector<bool> madeAlready(const std::vector<BatchJob>& jobs, const RunOptions& options,
                              std::vector<std::string>* hashes = nullptr);

// Runs `jobs` (already sharded). Throws Error(kGlUnavailable) when no context can be made.
Summary runBatch(const std::vector<BatchJob>& jobs, const RunOptions& options);

}  // namespace atelier::batch
