#pragma once
// A batch's progress and events: counters under one mutex, a progress line on stderr printed by
// its own thread (a bar on a terminal, a line every --progress-seconds otherwise), and with
// --json one event per job on stdout.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "batch_plan.hpp"
#include "batch_runner.hpp"

namespace atelier::batch {

// What one job cost on its own (a worker's render and readback, an encoder's encode) and how
// long it waited in the queue; zero for skipped jobs and those that failed before rendering.
struct JobTimes {
  double queueMs = 0, renderMs = 0, readbackMs = 0, encodeMs = 0;
};

class Reporter {
 public:
  Reporter(const RunOptions& o, std::size_t total);
  ~Reporter() { finish(); }
  Reporter(const Reporter&) = delete;
  Reporter& operator=(const Reporter&) = delete;

  // One job's end: `status` is "done", "skipped" or "failed" (with `error`). Thread-safe. The
  // --json event carries "ms" (render + readback + encode: the job's own cost, not the time
  // since the batch began), each part, "queue_ms", and "time" (UTC, ISO 8601, milliseconds).
  // "warnings" lists the model's import warnings (a missing .mtl or texture).
  void event(const BatchJob& b, const char* status, const JobTimes& times = {},
             const std::string& error = {}, const std::vector<std::string>& warnings = {});
  // Stops the progress thread and prints the last line; returns the counts (once; later calls
  // return them again).
  Summary finish();
  void interrupted();

 private:
  void clearLine() const;
  void printLoop();
  void print(bool last);

  const RunOptions& o_;
  std::chrono::steady_clock::time_point start_;
  bool tty_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool finished_ = false;
  Summary s_;
  std::thread printer_;
};

}  // namespace atelier::batch
