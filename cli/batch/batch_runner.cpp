#include "batch_runner.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <functional>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "atelier/core/clock.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/core/source_files.hpp"
#include "atelier/import/scene_import.hpp"
#include "atelier/importers/importer_pool.hpp"
#include "atelier/media/png.hpp"
#include "atelier/pool/render_pool.hpp"
#include "batch_outputs.hpp"
#include "batch_reporter.hpp"

#include <nlohmann/json.hpp>

namespace atelier::batch {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// The sidecar: one JSON line with the job's hash, the model's content key and the files its
// import read (so that a rerun can tell, by a stat or a re-hash, whether any changed).
std::string sidecarText(const std::string& jobHash, const Scene& scene) {
  nlohmann::json files = nlohmann::json::array();
  for (const SourceFile& f : scene.sources)
    files.push_back({{"path", f.path},
                     {"found", f.found},
                     {"bytes", f.bytes},
                     {"mtime_ns", f.mtimeNs},
                     {"sha256", f.sha256}});
  return nlohmann::json{{"job", jobHash}, {"model", scene.contentKey}, {"files", files}}.dump(
             -1, ' ', false, nlohmann::json::error_handler_t::replace) +
         "\n";
}

// What a sidecar says: the job's hash, the model's key and its files; nullopt when it is
// missing, unreadable or of an older format (the output is made again).
struct Sidecar {
  std::string job, model;
  std::vector<SourceFile> files;
};
std::optional<Sidecar> readSidecar(const fs::path& output) {
  std::ifstream in(sidecarOf(output), std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line) || line.size() > (std::size_t{4} << 20)) return std::nullopt;
  const nlohmann::json d = nlohmann::json::parse(line, nullptr, false);
  if (!d.is_object() || !d.contains("job") || !d.contains("model") || !d.contains("files") ||
      !d["files"].is_array() || d["files"].empty())
    return std::nullopt;
  try {
    Sidecar s{d["job"].get<std::string>(), d["model"].get<std::string>(), {}};
    for (const nlohmann::json& f : d["files"])
      s.files.push_back({f.at("path").get<std::string>(), f.at("found").get<bool>(),
                         f.at("bytes").get<std::uint64_t>(), f.at("mtime_ns").get<std::int64_t>(),
                         f.at("sha256").get<std::string>()});
    return s;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

// The jobs to do: those not up to date (madeAlready) are; the others are reported skipped.
// Fills `hashes` (one per job, by index) on the way.
std::vector<const BatchJob*> pendingJobs(const std::vector<BatchJob>& jobs, const RunOptions& o,
                                         Reporter& report, std::vector<std::string>& hashes) {
  std::vector<const BatchJob*> todo;
  const std::vector<bool> made = madeAlready(jobs, o, &hashes);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (made[i])
      report.event(jobs[i], "skipped");
    else
      todo.push_back(&jobs[i]);
  }
  return todo;
}

}  // namespace

std::vector<bool> madeAlready(const std::vector<BatchJob>& jobs, const RunOptions& o,
                              std::vector<std::string>* hashes) {
  std::vector<bool> made(jobs.size(), false);
  if (hashes) hashes->assign(jobs.size(), {});
  std::map<std::string, std::string> contentNow;  // model + its recorded files -> key now
  const auto upToDate = [&](const BatchJob& b, const std::string& hash) {
    std::error_code ec;
    if (!fs::is_regular_file(b.output, ec)) return false;
    if (o.sidecar && !fs::is_regular_file(sidecarJsonOf(b.output), ec)) return false;
    for (const auto& [pass, file] : b.passOutputs)
      if (!fs::is_regular_file(file, ec)) return false;
    const std::optional<Sidecar> recorded = readSidecar(b.output);
    if (!recorded || recorded->job != hash) return false;
    std::string files = b.model.string();
    for (const SourceFile& f : recorded->files) files += '\n' + f.path + '\t' + f.sha256;
    auto it = contentNow.find(files);
    if (it == contentNow.end())
      it = contentNow.emplace(files, contentKeyOf(currentSources(b.model, recorded->files))).first;
    return it->second == recorded->model;
  };
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const std::string hash = jobHash(jobs[i]);
    made[i] = !o.force && upToDate(jobs[i], hash);
    if (hashes) (*hashes)[i] = hash;
  }
  return made;
}

namespace {

struct ModelJobs {
  fs::path model;
  std::vector<const BatchJob*> jobs;
};

// Jobs grouped by model, in first-appearance order: each model is imported once.
std::vector<ModelJobs> byModel(const std::vector<const BatchJob*>& todo) {
  std::vector<ModelJobs> models;
  std::map<fs::path, std::size_t> index;
  for (const BatchJob* b : todo) {
    auto [it, fresh] = index.emplace(b->model, models.size());
    if (fresh) models.push_back({b->model, {}});
    models[it->second].jobs.push_back(b);
  }
  return models;
}

using SceneFuture = std::future<std::shared_ptr<const Scene>>;

// The next kImportsAhead models import while the current one renders: a fast style renders a
// model's jobs in less time than one import takes, so one import ahead left the workers idle
// (phong at 87% of the warm server's rate, whose two sandboxed importers run side by side).
// At most kImportsAhead + 1 scenes are held at once.
class ImportsAhead {
 public:
  static constexpr std::size_t kImportsAhead = 2;
  using Import = std::function<std::shared_ptr<const Scene>(const fs::path&)>;

  ImportsAhead(const std::vector<ModelJobs>& models, Import import)
      : models_(models), import_(std::move(import)) {
    more();
  }
  // The next model's import (in models' order); starts the one after.
  SceneFuture next() {
    SceneFuture current = std::move(ahead_.front());
    ahead_.pop_front();
    more();
    return current;
  }
  // Waits for the imports still running (a stopped batch leaves some).
  void wait() {
    for (SceneFuture& f : ahead_) f.wait();
  }

 private:
  void more() {
    while (next_ < models_.size() && ahead_.size() < kImportsAhead)
      ahead_.push_back(std::async(std::launch::async, import_, models_[next_++].model));
  }
  const std::vector<ModelJobs>& models_;
  Import import_;
  std::deque<SceneFuture> ahead_;
  std::size_t next_ = 0;
};

// The render pool, the importers and the jobs in flight of one batch.
class BatchRun {
 public:
  BatchRun(const RunOptions& o, Reporter& report, const std::vector<BatchJob>& jobs,
           const std::vector<std::string>& hashes)
      : o_(o), report_(report), jobs_(jobs), hashes_(hashes), pool_(poolOptions(o)) {
    // Two import workers: as many as imports run ahead.
    if (o.isolate)
      importer_ = std::make_unique<engine::ImporterPool>(
          engine::ImporterOptions::forTimeout(2, o.importTimeoutMs));
  }

  bool stopping() const {
    std::lock_guard lock(mutex_);
    return (o_.stop && o_.stop->load()) || (o_.failFast && failedOnce_);
  }

  // Imports `file` (in a sandboxed worker with --isolate), noting how long it took (for
  // sidecars). Throws Error as loadScene does.
  std::shared_ptr<const Scene> import(const fs::path& file) {
    ImportOptions options;
    options.maxTriangles = o_.maxTriangles;
    options.displayName = file.string();
    const auto start = Clock::now();
    auto scene =
        importer_ ? importer_->import(fs::absolute(file), fs::absolute(file).parent_path(), options)
                  : loadScene(file, options);
    std::lock_guard lock(mutex_);
    importMs_[scene.get()] =
        std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return scene;
  }

  // Queues every job of one model once its import is done (each fails with the import's
  // error when it failed), at most the pool's queue capacity in flight.
  void renderModel(const ModelJobs& model, SceneFuture imported) {
    std::shared_ptr<const Scene> scene;
    std::string importError;
    try {
      scene = imported.get();
    } catch (const std::exception& e) {
      importError = e.what();
    }
    for (const BatchJob* b : model.jobs) {
      if (stopping()) break;
      if (!scene) {
        fail(*b, importError);
        continue;
      }
      if (b == model.jobs.front() && !o_.json)  // once per model; --json events carry them
        for (const std::string& w : scene->warnings)
          std::fprintf(stderr, "atelier: warning: %s\n", w.c_str());
      if (o_.strict && !scene->warnings.empty()) {  // --strict: a grey thumbnail is a failure
        fail(*b,
             "import warnings (--strict): " + scene->warnings.front() +
                 (scene->warnings.size() > 1
                      ? " (and " + std::to_string(scene->warnings.size() - 1) + " more)"
                      : ""),
             scene->warnings);
        continue;
      }
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return inFlight_ < kQueueCapacity; });
        ++inFlight_;
      }
      submit(*b, scene);
    }
  }

  // Waits for the jobs in flight, then stops the pool.
  void finish() {
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return inFlight_ == 0; });
    }
    pool_.shutdown();
  }

 private:
  static constexpr std::size_t kQueueCapacity = 16;

  static engine::RenderPoolOptions poolOptions(const RunOptions& o) {
    engine::RenderPoolOptions po;
    po.workers = std::max(1, o.workers);
    po.encoders = 2;
    po.queueCapacity = kQueueCapacity;
    po.frameMemoryBytes = std::size_t{768} << 20;
    po.recycleAboveBytes = std::size_t{1024} << 20;
    return po;
  }

  void submit(const BatchJob& b, const std::shared_ptr<const Scene>& scene) {
    engine::RenderTask task;
    task.job = b.job;
    task.scene = scene;
    task.encoding = b.encoding;
    task.deadline = Clock::time_point::max();
    const bool queued = pool_.submit(std::move(task), [this, &b, scene](engine::RenderOutcome out) {
      const JobTimes times{out.queueMs, out.renderMs, out.readbackMs, out.encodeMs};
      const std::string error =
          out.error ? std::string(out.error->what()) : write(b, *scene, times, out);
      report_.event(b, error.empty() ? "done" : "failed", times, error, scene->warnings);
      std::lock_guard lock(mutex_);
      if (!error.empty()) failedOnce_ = true;
      --inFlight_;
      changed_.notify_all();
    });
    if (!queued) {
      {
        std::lock_guard lock(mutex_);
        --inFlight_;
      }
      fail(b, "the render queue refused the job");
    }
  }

  // Writes the image and, beside it, its sidecar (what resume compares) and with --sidecar
  // NAME.json. The error, or "".
  std::string write(const BatchJob& b, const Scene& scene, const JobTimes& times,
                    const engine::RenderOutcome& out) {
    const std::vector<std::uint8_t>& encoded = out.encoded;
    try {
      // The passes first: the sidecar that says "made" comes last.
      for (std::size_t i = 0; i < out.passes.size() && i < b.passOutputs.size(); ++i) {
        const fs::path& file = b.passOutputs[i].second;
        if (file.has_parent_path()) fs::create_directories(file.parent_path());
        writeFileAtomic(file, out.passes[i].png);
      }
      fs::create_directories(b.output.parent_path().empty() ? fs::path(".")
                                                            : b.output.parent_path());
      writeFileAtomic(b.output, encoded);
      const std::string line =
          sidecarText(hashes_[static_cast<std::size_t>(&b - jobs_.data())], scene);
      writeFileAtomic(sidecarOf(b.output),
                      std::span<const std::uint8_t>(
                          reinterpret_cast<const std::uint8_t*>(line.data()), line.size()));
      if (o_.sidecar) {
        double importMs = 0;
        {
          std::lock_guard lock(mutex_);
          importMs = importMs_[&scene];
        }
        const std::string doc =
            sidecarDocument(b, scene, times, importMs, encoded.size(), out.passes)
                .dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
            "\n";
        writeFileAtomic(sidecarJsonOf(b.output),
                        std::span<const std::uint8_t>(
                            reinterpret_cast<const std::uint8_t*>(doc.data()), doc.size()));
      }
      return {};
    } catch (const std::exception& e) {
      return e.what();
    }
  }

  void fail(const BatchJob& b, const std::string& error,
            const std::vector<std::string>& warnings = {}) {
    report_.event(b, "failed", {}, error, warnings);
    std::lock_guard lock(mutex_);
    failedOnce_ = true;
  }

  const RunOptions& o_;
  Reporter& report_;
  const std::vector<BatchJob>& jobs_;
  const std::vector<std::string>& hashes_;
  engine::RenderPool pool_;
  std::unique_ptr<engine::ImporterPool> importer_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::size_t inFlight_ = 0;
  bool failedOnce_ = false;
  std::map<const Scene*, double> importMs_;  // each model's import, for sidecars
};

}  // namespace

Summary runBatch(const std::vector<BatchJob>& jobs, const RunOptions& o) {
  Reporter report(o, jobs.size());
  std::vector<std::string> hashes(jobs.size());
  const std::vector<ModelJobs> models = byModel(pendingJobs(jobs, o, report, hashes));
  if (models.empty()) return report.finish();
  BatchRun run(o, report, jobs, hashes);
  ImportsAhead ahead(models, [&run](const fs::path& file) { return run.import(file); });
  for (std::size_t m = 0; m < models.size() && !run.stopping(); ++m)
    run.renderModel(models[m], ahead.next());
  ahead.wait();
  run.finish();
  if (o.stop && o.stop->load()) report.interrupted();
  return report.finish();
}

}  // namespace atelier::batch
