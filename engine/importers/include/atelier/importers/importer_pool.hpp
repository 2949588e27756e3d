#pragma once
// Imports in other processes: a few `atelier-bin import-worker` processes (each its own
// process group), started with the pool and again after one dies. An import that crashes the
// importer, runs out of its memory or passes --import-timeout becomes Error(kInvalidModel)
// with a plain message; the server never parses a model itself.
#include <sys/types.h>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "atelier/core/scene.hpp"
#include "atelier/import/scene_import.hpp"
#include "atelier/importers/sandbox.hpp"

namespace atelier::engine {

struct ImporterOptions {
  int workers = 2;
  std::chrono::milliseconds timeout{10000};
  SandboxLimits limits;

  // `workers` processes whose imports end at `timeoutMs`, and whose CPU limit is that plus 5 s
  // (the timeout kills first; the CPU limit catches a child the timeout would miss).
  static ImporterOptions forTimeout(int workers, int timeoutMs) {
    ImporterOptions io;
    io.workers = workers;
    io.timeout = std::chrono::milliseconds(timeoutMs);
    io.limits.cpuSeconds = timeoutMs / 1000 + 5;
    return io;
  }
};

class ImporterPool {
 public:
  // Starts the workers. Throws Error(kInternal) when a process cannot be started.
  explicit ImporterPool(ImporterOptions options);
  ~ImporterPool();  // kills the workers and whatever they are importing
  ImporterPool(const ImporterPool&) = delete;
  ImporterPool& operator=(const ImporterPool&) = delete;

  // Imports `file` in a sandboxed child that may read only below `root`. Throws what the
  // import throws (Error kInvalidModel / kLimitExceeded, messages naming options.displayName)
  // and Error(kInvalidModel) "import took longer than N s" or "the importer crashed on this
  // file (...)"; the scene blob is checked completely (deserializeScene) before use.
  // Waiting for a free worker ends at `deadline`: Error(kTimeout) "every importer is busy"
  // (the request's deadline; imports that hang must not hold every other request).
  std::shared_ptr<const Scene> import(const std::filesystem::path& file,
                                      const std::filesystem::path& root,
                                      const ImportOptions& options,
                                      std::chrono::steady_clock::time_point deadline =
                                          std::chrono::steady_clock::time_point::max());

  // Kills every worker now (shutdown: an import in progress fails at once).
  void killAll();

  SandboxReport sandbox() const { return sandbox_; }
  std::size_t crashes() const;
  std::size_t timeouts() const;
  // Process ids of the workers (tests kill their children).
  std::vector<pid_t> workerPids() const;

 private:
  struct Worker {
    pid_t pid = -1;
    int toWorker = -1, fromWorker = -1;
    bool busy = false;
  };
  void spawn(Worker& w);
  void reap(Worker& w, bool kill);
  Worker& acquire(std::chrono::steady_clock::time_point deadline, const std::string& name);
  void release(Worker& w);

  ImporterOptions options_;
  SandboxReport sandbox_;
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  std::vector<Worker> workers_;
  std::size_t crashes_ = 0, timeouts_ = 0;
  bool stopped_ = false;
};

}  // namespace atelier::engine
