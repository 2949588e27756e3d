#include "batch_reporter.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>

#include <nlohmann/json.hpp>

#include "atelier/core/clock.hpp"
#include "atelier/core/utc_time.hpp"

namespace atelier::batch {

using Clock = std::chrono::steady_clock;

Reporter::Reporter(const RunOptions& o, std::size_t total) : o_(o), start_(Clock::now()) {
  s_.total = total;
  tty_ = isatty(STDERR_FILENO);
  if (!o_.quiet) printer_ = std::thread([this] { printLoop(); });
}

namespace {

double rounded(double ms) {
  return std::round(ms * 100) / 100;
}

}  // namespace

void Reporter::event(const BatchJob& b, const char* status, const JobTimes& t,
                     const std::string& error, const std::vector<std::string>& warnings) {
  std::lock_guard lock(mutex_);
  s_.jobs[b.index] = JobOutcome{status, error, warnings};
  if (!warnings.empty()) ++s_.warned;
  if (std::string(status) == "done") ++s_.done;
  if (std::string(status) == "skipped") ++s_.skipped;
  if (std::string(status) == "failed") {
    ++s_.failed;
    if (!o_.json) {
      clearLine();
      std::fprintf(stderr, "atelier: error: %s (%s -> %s)\n", error.c_str(), b.job.style.c_str(),
                   b.output.c_str());
    }
  }
  if (!o_.json) return;
  nlohmann::json e = {{"index", b.index},
                      {"model", b.model.string()},
                      {"style", b.job.style},
                      {"view", b.view},
                      {"output", b.output.string()},
                      {"ms", rounded(t.renderMs + t.readbackMs + t.encodeMs)},
                      {"render_ms", rounded(t.renderMs)},
                      {"readback_ms", rounded(t.readbackMs)},
                      {"encode_ms", rounded(t.encodeMs)},
                      {"queue_ms", rounded(t.queueMs)},
                      {"time", utcNowIso(true)},
                      {"status", status}};
  if (!error.empty()) e["error"] = error;
  if (!warnings.empty()) e["warnings"] = warnings;
  std::fputs((e.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n").c_str(),
             stdout);
  std::fflush(stdout);
}

Summary Reporter::finish() {
  {
    std::lock_guard lock(mutex_);
    if (finished_) return s_;
    finished_ = true;
    s_.seconds = msSince(start_) / 1000.0;
  }
  wake_.notify_all();
  if (printer_.joinable()) printer_.join();
  if (!o_.quiet) print(true);
  return s_;
}

void Reporter::interrupted() {
  std::lock_guard lock(mutex_);
  s_.interrupted = true;
}

void Reporter::clearLine() const {
  if (tty_ && !o_.quiet) std::fputs("\r\033[K", stderr);
}

void Reporter::printLoop() {
  std::unique_lock lock(mutex_);
  const auto every = tty_ ? std::chrono::milliseconds(250)
                          : std::chrono::milliseconds(1000 * std::max(1, o_.progressSeconds));
  while (!wake_.wait_for(lock, every, [&] { return finished_; })) {
    lock.unlock();
    print(false);
    lock.lock();
  }
}

void Reporter::print(bool last) {
  std::lock_guard lock(mutex_);
  const std::size_t finished = s_.done + s_.skipped + s_.failed;
  const double seconds = msSince(start_) / 1000.0;
  const double rate = seconds > 0 ? s_.done / seconds : 0;
  const double eta = rate > 0 ? (s_.total - finished) / rate : 0;
  char line[256];
  std::snprintf(line, sizeof line,
                "%zu/%zu images, %.1f images/s, %zu skipped, %zu failed, %s %.1f s", finished,
                s_.total, rate, s_.skipped, s_.failed, last ? "took" : "ETA", last ? seconds : eta);
  if (tty_) {
    const int width = 24;
    const int filled = s_.total ? static_cast<int>(width * finished / s_.total) : width;
    std::fprintf(stderr, "\r\033[K[%s%s] %s%s", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), line, last ? "\n" : "");
  } else {
    std::fprintf(stderr, "atelier batch: %s\n", line);
  }
  std::fflush(stderr);
}

}  // namespace atelier::batch
