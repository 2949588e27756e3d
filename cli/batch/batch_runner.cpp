#include "batch_runner.hpp"

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <future>
#include <map>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "atelier/core/clock.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/import/scene_import.hpp"
#include "atelier/importers/importer_pool.hpp"
#include "atelier/media/png.hpp"
#include "atelier/pool/render_pool.hpp"

namespace atelier::batch {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// Whether `output` exists and was made by this very job.
bool upToDate(const fs::path& output, const std::string& hash) {
  std::error_code ec;
  if (!fs::is_regular_file(output, ec)) return false;
  std::FILE* f = std::fopen(sidecarOf(output).c_str(), "r");
  if (!f) return false;
  char buf[64] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  return std::string(buf, n) == hash + "\n";
}

// Progress and events: counters under one mutex, printed by their own thread.
class Reporter {
 public:
  Reporter(const RunOptions& o, std::size_t total) : o_(o), start_(Clock::now()) {
    s_.total = total;
    tty_ = isatty(STDERR_FILENO);
    if (!o_.quiet) printer_ = std::thread([this] { printLoop(); });
  }
  ~Reporter() { finish(); }

  void event(const BatchJob& b, const char* status, double ms, const std::string& error = {}) {
    std::lock_guard lock(mutex_);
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
    nlohmann::json e = {{"index", b.index}, {"model", b.model.string()},   {"style", b.job.style},
                        {"view", b.view},   {"output", b.output.string()}, {"ms", ms},
                        {"status", status}};
    if (!error.empty()) e["error"] = error;
    std::fputs((e.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n").c_str(),
               stdout);
    std::fflush(stdout);
  }

  Summary finish() {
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

  void interrupted() {
    std::lock_guard lock(mutex_);
    s_.interrupted = true;
  }

 private:
  void clearLine() {
    if (tty_ && !o_.quiet) std::fputs("\r\033[K", stderr);
  }
  void printLoop() {
    std::unique_lock lock(mutex_);
    const auto every = tty_ ? std::chrono::milliseconds(250)
                            : std::chrono::milliseconds(1000 * std::max(1, o_.progressSeconds));
    while (!wake_.wait_for(lock, every, [&] { return finished_; })) {
      lock.unlock();
      print(false);
      lock.lock();
    }
  }
  void print(bool last) {
    std::lock_guard lock(mutex_);
    const std::size_t finished = s_.done + s_.skipped + s_.failed;
    const double seconds = msSince(start_) / 1000.0;
    const double rate = seconds > 0 ? s_.done / seconds : 0;
    const double eta = rate > 0 ? (s_.total - finished) / rate : 0;
    char line[256];
    std::snprintf(line, sizeof line,
                  "%zu/%zu images, %.1f images/s, %zu skipped, %zu failed, %s %.1f s", finished,
                  s_.total, rate, s_.skipped, s_.failed, last ? "took" : "ETA",
                  last ? seconds : eta);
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

  const RunOptions& o_;
  Clock::time_point start_;
  bool tty_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool finished_ = false;
  Summary s_;
  std::thread printer_;
};

}  // namespace

Summary runBatch(const std::vector<BatchJob>& jobs, const RunOptions& o) {
  Reporter report(o, jobs.size());
  // What is already made from the same job is skipped (unless --force).
  std::vector<const BatchJob*> todo;
  std::vector<std::string> hashes(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    hashes[i] = jobHash(jobs[i]);
    if (!o.force && upToDate(jobs[i].output, hashes[i]))
      report.event(jobs[i], "skipped", 0);
    else
      todo.push_back(&jobs[i]);
  }
  // Jobs grouped by model, in first-appearance order: each model is imported once.
  std::vector<std::pair<fs::path, std::vector<const BatchJob*>>> models;
  std::map<fs::path, std::size_t> modelIndex;
  for (const BatchJob* b : todo) {
    auto [it, fresh] = modelIndex.emplace(b->model, models.size());
    if (fresh) models.push_back({b->model, {}});
    models[it->second].second.push_back(b);
  }
  if (models.empty()) return report.finish();

  engine::RenderPoolOptions po;
  po.workers = std::max(1, o.workers);
  po.encoders = 2;
  po.queueCapacity = 16;
  po.frameMemoryBytes = std::size_t{768} << 20;
  po.recycleAboveBytes = std::size_t{1024} << 20;
  engine::RenderPool pool(po);

  std::unique_ptr<engine::ImporterPool> importer;
  if (o.isolate) {
    // Two workers: as many as imports run ahead.
    importer = std::make_unique<engine::ImporterPool>(
        engine::ImporterOptions::forTimeout(2, o.importTimeoutMs));
  }
  const auto import = [&](const fs::path& file) -> std::shared_ptr<const Scene> {
    ImportOptions options;
    options.maxTriangles = o.maxTriangles;
    options.displayName = file.string();
    if (importer)
      return importer->import(fs::absolute(file), fs::absolute(file).parent_path(), options);
    return loadScene(file, options);
  };

  std::mutex mutex;
  std::condition_variable changed;
  std::size_t inFlight = 0;
  bool failedOnce = false;
  const auto stopping = [&] { return (o.stop && o.stop->load()) || (o.failFast && failedOnce); };

  // The next kImportsAhead models import while the current one renders: a fast style renders a
  // model's jobs in less time than one import takes, so one import ahead left the workers idle
  // (phong at 87% of the warm server's rate, whose two sandboxed importers run side by side).
  // At most kImportsAhead + 1 scenes are held at once.
  constexpr std::size_t kImportsAhead = 2;
  std::deque<std::future<std::shared_ptr<const Scene>>> ahead;
  std::size_t nextImport = 0;
  const auto importMore = [&] {
    while (nextImport < models.size() && ahead.size() < kImportsAhead)
      ahead.push_back(std::async(std::launch::async, import, models[nextImport++].first));
  };
  importMore();
  for (std::size_t m = 0; m < models.size() && !stopping(); ++m) {
    std::shared_ptr<const Scene> scene;
    std::string importError;
    try {
      auto current = std::move(ahead.front());
      ahead.pop_front();
      importMore();
      scene = current.get();
    } catch (const std::exception& e) {
      importError = e.what();
    }
    for (const BatchJob* b : models[m].second) {
      if (stopping()) break;
      if (!scene) {
        report.event(*b, "failed", 0, importError);
        std::lock_guard lock(mutex);
        failedOnce = true;
        continue;
      }
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return inFlight < po.queueCapacity; });
        ++inFlight;
      }
      engine::RenderTask task;
      task.job = b->job;
      task.scene = scene;
      task.encoding = b->encoding;
      task.deadline = Clock::time_point::max();
      const auto started = Clock::now();
      const std::string hash = hashes[static_cast<std::size_t>(b - jobs.data())];
      const bool queued = pool.submit(std::move(task), [&, b, started,
                                                        hash](engine::RenderOutcome out) {
        std::string error;
        if (out.error) {
          error = out.error->what();
        } else {
          try {
            fs::create_directories(b->output.parent_path().empty() ? fs::path(".")
                                                                   : b->output.parent_path());
            writeFileAtomic(b->output, out.encoded);
            const std::string line = hash + "\n";
            writeFileAtomic(sidecarOf(b->output),
                            std::span<const std::uint8_t>(
                                reinterpret_cast<const std::uint8_t*>(line.data()), line.size()));
          } catch (const std::exception& e) {
            error = e.what();
          }
        }
        report.event(*b, error.empty() ? "done" : "failed", msSince(started), error);
        std::lock_guard lock(mutex);
        if (!error.empty()) failedOnce = true;
        --inFlight;
        changed.notify_all();
      });
      if (!queued) {
        report.event(*b, "failed", 0, "the render queue refused the job");
        std::lock_guard lock(mutex);
        --inFlight;
        failedOnce = true;
      }
    }
  }
  for (auto& f : ahead) f.wait();
  {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return inFlight == 0; });
  }
  pool.shutdown();
  if (o.stop && o.stop->load()) report.interrupted();
  return report.finish();
}

}  // namespace atelier::batch
