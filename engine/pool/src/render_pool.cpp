#include "atelier/pool/render_pool.hpp"

#include "atelier/core/clock.hpp"

#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <map>

#include "atelier/core/log_event.hpp"
#include "atelier/core/resident_memory.hpp"
#include "atelier/core/styles.hpp"
#include "atelier/gl/renderer.hpp"
#include "atelier/media/image_format.hpp"
#include "atelier/service/frame_reservation.hpp"
#include "atelier/service/scene_residency.hpp"

namespace atelier::engine {

// A task's frame memory: the frame (a sheet's cells are drawn one after another at the same
// size: the largest of them) and its images until encoded (the read-back image and the PNG; a
// sheet's cells, the composed sheet and its PNG).
struct MemoryNeed {
  std::size_t frame = 0, images = 0;
  std::size_t total() const { return frame + images; }
};

namespace {

// Hands an outcome to its callback; nothing the callback throws may end a worker thread.
void deliver(const RenderCallback& done, RenderOutcome outcome) {
  try {
    done(std::move(outcome));
  } catch (const std::exception& e) {
    logEvent("error", "callback_failed", std::string("render callback failed: ") + e.what());
  } catch (...) {
    logEvent("error", "callback_failed", "render callback failed");
  }
}

constexpr std::size_t kScenesPerContext = 16;  // GPU copies kept per worker (LRU), at most

constexpr std::size_t kMiB = std::size_t{1} << 20;

// How the frame of one job (or sheet cell) is sized.
enum class Sizing {
  kEstimate,   // the style's largest measured footprint (cheap jobs: no probe)
  kProbe,      // measured for these parameters (Renderer::probeFrameBytes: a few ms)
  kWorstCase,  // the most any style may take
};

MemoryNeed memoryNeed(Renderer& renderer, const RenderTask& task, Sizing sizing) {
  const auto frameOf = [&](const RenderJob& job) {
    switch (sizing) {
      case Sizing::kProbe: return renderer.probeFrameBytes(job);
      case Sizing::kWorstCase: return renderer.frameBytesWorstCase(job);
      default: return renderer.frameBytesEstimate(job);
    }
  };
  const std::size_t imageBytes = std::size_t{4} * task.job.width * task.job.height;
  MemoryNeed need;
  if (task.sheetStyles.empty()) {
    need.frame = frameOf(task.job);
    need.images = 2 * imageBytes;
    if (task.job.passes) {
      // The passes' single-sample target (4 attachments and depth, resolved: 32 bytes a
      // pixel) and their CPU side: four read backs (28), the passes (8: depth 2, normal 3,
      // mask and the two palette id maps 1 each) and at most as much again in their PNGs.
      need.frame += 40 * imageBytes / 4;
      need.images += 44 * imageBytes / 4;
    }
    return need;
  }
  RenderJob cell = task.job;
  for (const std::string& style : task.sheetStyles) {
    cell.style = style;
    need.frame = std::max(need.frame, frameOf(cell));
  }
  need.images = 3 * task.sheetStyles.size() * imageBytes;
  return need;
}

std::string mib(std::size_t bytes) {
  return std::to_string((bytes + kMiB - 1) / kMiB) + " MiB";
}

// The cost model's view of a task: its style ("sheet" for sheets) and the pixels it draws.
std::string costStyle(const RenderTask& task) {
  return task.sheetStyles.empty() ? task.job.style : std::string("sheet");
}
double costPixels(const RenderTask& task) {
  const double cells =
      task.sheetStyles.empty() ? 1.0 : static_cast<double>(task.sheetStyles.size());
  return static_cast<double>(task.job.width) * task.job.height * cells;
}

}  // namespace

// Every style and preset, with one sample (the web client's drag previews) and with the default
// samples (its full images), at one small size. What a warm-up can do ahead of any request is
// compile each program, build llvmpipe's shader variants (per program and sample count) and
// measure each style's per-pixel footprint (RenderPool sizes jobs by it). Sizes cannot be
// warmed ahead: the web client renders at its box times the device pixel ratio, so every
// client asks for its own, and a first frame at a new size pays for its targets either way.
std::vector<RenderJob> warmupJobs() {
  const std::vector<std::string> names = styleAndPresetNames();
  std::vector<RenderJob> jobs;
  for (const int samples : {1, RenderJob{}.samples})
    for (const std::string& name : names) {
      RenderJob job;
      job.style = name;
      job.width = 320;
      job.height = 240;
      job.samples = samples;
      jobs.push_back(job);
    }
  return jobs;
}

bool isCheap(const RenderTask& task) {
  const std::size_t cells = task.sheetStyles.empty() ? 1 : task.sheetStyles.size();
  const double pixels = static_cast<double>(task.job.width) * task.job.height * cells *
                        std::max(1, task.job.samples) / 4.0;
  const std::size_t triangles = task.scene ? task.scene->stats.triangles : 0;
  return pixels <= 1024.0 * 1024.0 && triangles <= 200'000;
}

struct RenderPool::Worker {
  Worker(MemoryBudget& budget, std::size_t sceneBytes, GlContextOptions options)
      : gl(options), memory(budget), scenes(kScenesPerContext, sceneBytes) {}
  GlContextOptions gl;
  std::unique_ptr<GlContext> context;
  std::unique_ptr<Renderer> renderer;
  FrameReservation memory;     // its share of the frame memory: kept targets, then the frame
  SceneResidency scenes;       // the scenes it keeps GPU copies of
  std::size_t rssAtStart = 0;  // this process's RSS when this worker's context was ready
  std::uint64_t releasesSeen = 0;

  void forgetScenes(const std::vector<std::uint64_t>& ids) const {
    for (std::uint64_t id : ids) renderer->forget(id);
  }
};

RenderPool::RenderPool(RenderPoolOptions options)
    : queue_(options.queueCapacity),
      options_(std::move(options)),
      memory_(options_.frameMemoryBytes),
      // Half the budget stays free for frames in flight; a worker keeps at most 256 MiB (its
      // last few target shapes: previews and full images alternate).
      keepPerWorker_(std::min<std::size_t>(
          256 * kMiB, options_.frameMemoryBytes /
                          (2 * static_cast<std::size_t>(std::max(1, options_.workers))))) {
  for (int i = 0; i < std::max(1, options_.workers); ++i) {
    std::promise<GlInfo> ready;
    std::future<GlInfo> info = ready.get_future();
    GlContextOptions mine = options_.gl;
    mine.slot = i;  // distinct software displays render in parallel
    workers_.emplace_back(&RenderPool::workerLoop, this, std::move(ready), mine);
    try {
      glInfo_ = info.get();
    } catch (...) {
      shutdown();
      throw;
    }
  }
  for (int i = 0; i < std::max(1, options_.encoders); ++i)
    encoders_.emplace_back(&RenderPool::encoderLoop, this);
}

RenderPool::~RenderPool() {
  shutdown();
}

bool RenderPool::submit(RenderTask task, RenderCallback done) {
  std::lock_guard lock(mutex_);
  if (stopping_) return false;
  const bool cheap = isCheap(task);
  if (!queue_.push(QueuedRender{std::move(task), std::move(done), std::chrono::steady_clock::now()},
                   cheap))
    return false;
  wake_.notify_one();
  return true;
}

std::size_t RenderPool::queueDepth() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

void RenderPool::shutdown(std::chrono::steady_clock::time_point abandonAfter) {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    abandonAfter_ = std::min(abandonAfter_, abandonAfter);
  }
  wake_.notify_all();
  for (std::thread& t : workers_)
    if (t.joinable()) t.join();
  {
    std::lock_guard lock(encodeMutex_);
    encodeStopping_ = true;
  }
  encodeWake_.notify_all();
  for (std::thread& t : encoders_)
    if (t.joinable()) t.join();
}

void RenderPool::warmUp(Renderer& renderer) {
  const auto sphere = makeSphereScene(24, 48);
  for (const RenderJob& job : options_.warmup) {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) break;
    }
    try {
      renderer.render(*sphere, job);
    } catch (const std::exception& e) {
      // The style may fail for real requests too: say so, and health reports the count.
      ++warmupFailures_;
      logEvent("error", "warmup_failed",
               "warm-up of " + job.style + " at " + std::to_string(job.width) + "x" +
                   std::to_string(job.height) + " failed: " + e.what(),
               {{"style", job.style}});
    }
  }
  renderer.forget(sphere->id);
}

void RenderPool::workerLoop(std::promise<GlInfo> ready, GlContextOptions gl) {
  Worker w(memory_, options_.sceneBytesPerWorker, gl);
  try {
    w.context = GlContext::create(gl);
    w.renderer = std::make_unique<Renderer>(*w.context);
    // Nothing to warm: warm as soon as the context exists (before the constructor returns,
    // so health never reports a cold worker that is ready).
    if (options_.warmup.empty()) ++warm_;
    ready.set_value(w.context->info());
  } catch (...) {
    ready.set_exception(std::current_exception());
    return;
  }
  if (!options_.warmup.empty()) {
    warmUp(*w.renderer);
    ++warm_;
  }
  w.rssAtStart = residentBytes();
  // The targets the warm-up left, within this worker's share, if the budget has room for them.
  w.renderer->releaseRetained(keepPerWorker_);
  if (!w.memory.tryHold(w.renderer->retainedBytes())) w.renderer->releaseRetained(0);
  for (;;) {
    QueuedRender item;
    bool abandon = false;
    if (!nextRender(w, item, abandon)) break;
    const auto start = std::chrono::steady_clock::now();
    const std::optional<double> expected = costs_.expectMs(
        costStyle(item.task), item.task.scene->stats.triangles, costPixels(item.task));
    const StartDecision decision =
        abandon
            ? StartDecision::kShuttingDown
            : decideStart(item.task, start, std::chrono::steady_clock::time_point::max(), expected);
    if (decision != StartDecision::kRender) {
      RenderOutcome outcome = notStarted(decision);
      outcome.queueMs = msBetween(item.queued, start);
      if (decision == StartDecision::kTooLate) outcome.expectedMs = *expected;
      deliver(item.done, std::move(outcome));
      continue;
    }
    w.forgetScenes(w.scenes.use(item.task.scene));
    const bool heavy = !isCheap(item.task);
    ++busy_;
    renderItem(w, item, start);
    --busy_;
    if (heavy) maybeRestartContext(w, residentBytes(), queueDepth() == 0);
  }
  // Contexts die on their own thread, before the thread ends (never inside exit()).
  w.memory.release();
  w.scenes.clear();
  w.renderer.reset();
  w.context.reset();
}

bool RenderPool::nextRender(Worker& w, QueuedRender& render, bool& abandon) {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock,
               [&] { return stopping_ || queue_.size() > 0 || releasesAsked_ != w.releasesSeen; });
    w.releasesSeen = releasesAsked_;
    if (stopping_ || queue_.size() > 0) break;
    // Idle, and another worker waits for frame memory: give back the targets kept for reuse
    // (GL calls on this thread, which owns them).
    lock.unlock();
    w.renderer->releaseRetained(0);
    w.memory.release();
    lock.lock();
  }
  std::optional<QueuedRender> next = queue_.takeNext();
  if (!next) return false;  // stopping and drained
  render = std::move(*next);
  abandon = std::chrono::steady_clock::now() >= abandonAfter_;
  return true;
}

void RenderPool::maybeRestartContext(Worker& w, std::size_t rss, bool idle) {
  // llvmpipe keeps memory of its own after frames of large meshes at large sizes (hundreds
  // of MB per context, not ours to free): the worker starts a fresh context when the process
  // is past the limit, or when nothing waits and it grew by more than kRegrowth since this
  // context began (so memory returns after a burst, at the price of recompiled shaders).
  constexpr std::size_t kRegrowth = 256 * kMiB;
  if (options_.recycleAboveBytes == 0 ||
      !(rss > options_.recycleAboveBytes || (idle && rss > w.rssAtStart + kRegrowth)))
    return;
  w.memory.release();
  w.forgetScenes(w.scenes.clear());
  w.renderer.reset();
  w.context.reset();
  while (!w.context) {
    try {
      w.context = GlContext::create(w.gl);
    } catch (const std::exception& e) {
      logEvent("error", "context_restart_failed",
               std::string("a worker could not restart its GL context: ") + e.what());
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  }
  w.renderer = std::make_unique<Renderer>(*w.context);
  ++recycles_;
  w.rssAtStart = residentBytes();
}

void RenderPool::renderItem(Worker& w, QueuedRender& item,
                            std::chrono::steady_clock::time_point start) {
  auto outcome = std::make_shared<RenderOutcome>();
  outcome->queueMs = msBetween(item.queued, start);
  RenderTask& task = item.task;
  Renderer& renderer = *w.renderer;
  // Fewer MSAA samples when the frame would not fit the budget with the ones asked for (the
  // answer says how many were used); refused when it does not fit even with one.
  // Heavy jobs are sized for their parameters (a probe costs a few ms, they take seconds), and
  // so are styles not measured yet (without a warm-up).
  bool measured = renderer.hasFootprint(task.job.style);
  for (const std::string& style : task.sheetStyles)
    measured = measured && renderer.hasFootprint(style);
  const Sizing sizing = isCheap(task) && measured ? Sizing::kEstimate : Sizing::kProbe;
  MemoryNeed need;
  try {
    need = memoryNeed(renderer, task, sizing);
    while (task.job.samples > 1 && need.total() > memory_.capacity()) {
      task.job.samples /= 2;
      need = memoryNeed(renderer, task, sizing);
    }
  } catch (const Error& e) {  // the probe fails as the render would (invalid parameters)
    outcome->error = e;
    return deliver(item.done, std::move(*outcome));
  } catch (const std::exception& e) {
    outcome->error = Error(ErrorCode::kInternal, e.what());
    return deliver(item.done, std::move(*outcome));
  }
  if (need.total() > memory_.capacity()) {
    outcome->error =
        Error(ErrorCode::kLimitExceeded,
              "a " + std::to_string(task.job.width) + "x" + std::to_string(task.job.height) +
                  " render needs " + mib(need.total()) + " of frame memory, more than the " +
                  mib(memory_.capacity()) + " allowed (--render-memory-mb)");
    return deliver(item.done, std::move(*outcome));
  }
  if (!reserve(w, task, need.total())) {
    {
      std::lock_guard lock(mutex_);
      outcome->shuttingDown = stopping_;
      if (!stopping_ && !task.unwanted() && std::chrono::steady_clock::now() < task.deadline) {
        queue_.pushFrontHeavy(std::move(item));  // a cheap job came first: back to the head
        wake_.notify_one();
        return;
      }
    }
    outcome->abandoned = !outcome->shuttingDown && task.unwanted();
    outcome->superseded = outcome->abandoned && task.wasSuperseded();
    outcome->timedOut = !outcome->shuttingDown && !outcome->abandoned;
    return deliver(item.done, std::move(*outcome));
  }
  Image image = draw(w, task, need, *outcome);
  outcome->renderMs = msBetween(start, std::chrono::steady_clock::now()) - outcome->readbackMs;

  // Keep at most keepPerWorker_ of targets; the images' share goes with them to the encoder.
  renderer.releaseRetained(keepPerWorker_);
  const FrameReservation::Settled settled =
      w.memory.settle(renderer.retainedBytes(), need.images, outcome->error.has_value());
  // glibc keeps freed heap pages of mid-sized blocks; hand large frees back to the system.
  if (settled.freed >= 64 * kMiB) malloc_trim(0);
  if (outcome->error) return deliver(item.done, std::move(*outcome));
  encode(item, outcome, std::move(image), settled.images);
}

bool RenderPool::reserve(Worker& w, const RenderTask& task, std::size_t bytes) {
  // A heavy job waiting for memory steps aside when a cheap one arrives (requeued by the
  // caller): a waiting worker must not starve the small jobs the other one cannot take.
  const bool heavy = !isCheap(task);
  return w.memory.reserve(
      bytes, task.deadline, [&] { w.renderer->releaseRetained(0); },
      [&] {  // idle workers give back what they keep (a big render on an idle server waited)
        {
          std::lock_guard lock(mutex_);
          ++releasesAsked_;
        }
        wake_.notify_all();
      },
      [&] {
        std::lock_guard lock(mutex_);
        return stopping_ || task.unwanted() || (heavy && queue_.hasCheap());
      });
}

Image RenderPool::draw(Worker& w, RenderTask& task, MemoryNeed& need, RenderOutcome& outcome) {
  Renderer& renderer = *w.renderer;
  Image image;
  for (int attempt = 0;; ++attempt) {
    renderer.limitFrameBytes(w.memory.held() - need.images);
    try {
      RenderResult r = task.sheetStyles.empty()
                           ? renderer.render(*task.scene, task.job, task.deadline)
                           : renderer.renderSheet(*task.scene, task.job, task.sheetStyles,
                                                  task.sheetColumns, task.deadline);
      outcome.readbackMs = r.timings.readbackMs;
      outcome.samplesUsed = r.samplesUsed;
      outcome.rawPasses = std::move(r.passes);
      image = std::move(r.image);
      outcome.error.reset();
    } catch (const Error& e) {
      outcome.error = e;
    } catch (const std::bad_alloc&) {
      outcome.error = Error(ErrorCode::kLimitExceeded, "the render ran out of memory");
    } catch (const std::exception& e) {
      outcome.error = Error(ErrorCode::kInternal, e.what());
    } catch (...) {
      outcome.error = Error(ErrorCode::kInternal, "unknown failure in the renderer");
    }
    // A style that needed more than its measured footprint (parameters that add passes) is
    // drawn once more with room for the worst case, when that fits.
    if (attempt > 0 || !outcome.error || !renderer.lastRenderHitFrameLimit()) break;
    const MemoryNeed worst = memoryNeed(renderer, task, Sizing::kWorstCase);
    if (worst.total() > memory_.capacity() || !reserve(w, task, worst.total())) break;
    need = worst;
  }
  return image;
}

void RenderPool::encode(QueuedRender& item, const std::shared_ptr<RenderOutcome>& outcome,
                        Image image, std::size_t imagesBytes) {
  const RenderTask& task = item.task;
  auto shared = std::make_shared<Image>(std::move(image));
  {
    std::lock_guard lock(encodeMutex_);
    encodeQueue_.emplace_back([this, outcome, done = std::move(item.done), shared, imagesBytes,
                               encoding = task.encoding, raw = task.rawImage,
                               style = costStyle(task), triangles = task.scene->stats.triangles,
                               pixels = costPixels(task)]() mutable {
      const auto t = std::chrono::steady_clock::now();
      try {
        if (raw)
          outcome->image = std::move(*shared);
        else
          outcome->encoded = encodeImage(*shared, encoding);
        for (PassImage& p : outcome->rawPasses) {
          outcome->passes.push_back({p.pass, encodePassPng(p), std::move(p.text)});
          p.data = {};
        }
        outcome->rawPasses.clear();
      } catch (const Error& e) {
        outcome->error = e;
      } catch (const std::bad_alloc&) {
        outcome->error = Error(ErrorCode::kLimitExceeded, "image encoding ran out of memory");
      } catch (...) {
        outcome->error = Error(ErrorCode::kInternal, "unknown failure in the image encoder");
      }
      outcome->encodeMs = msBetween(t, std::chrono::steady_clock::now());
      if (!outcome->error)
        costs_.record(style, triangles, pixels,
                      outcome->renderMs + outcome->readbackMs + outcome->encodeMs);
      shared.reset();
      memory_.give(imagesBytes);
      deliver(done, std::move(*outcome));
    });
  }
  encodeWake_.notify_one();
}

void RenderPool::encoderLoop() {
  for (;;) {
    std::function<void()> work;
    {
      std::unique_lock lock(encodeMutex_);
      encodeWake_.wait(lock, [&] { return encodeStopping_ || !encodeQueue_.empty(); });
      if (encodeQueue_.empty()) return;
      work = std::move(encodeQueue_.front());
      encodeQueue_.pop_front();
    }
    work();
  }
}

}  // namespace atelier::engine
