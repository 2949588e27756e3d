#include "atelier/pool/render_pool.hpp"

#include "atelier/core/clock.hpp"

#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <tuple>

#include "atelier/media/image_format.hpp"
#include "atelier/gl/renderer.hpp"
#include "atelier/core/styles.hpp"
#include "atelier/core/resident_memory.hpp"

namespace atelier::engine {

namespace {

// Hands an outcome to its callback; nothing the callback throws may end a worker thread.
void deliver(const RenderCallback& done, RenderOutcome outcome) {
  try {
    done(std::move(outcome));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "atelier: render callback failed: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "atelier: render callback failed\n");
  }
}

constexpr std::size_t kScenesPerContext = 16;  // GPU copies kept per worker (LRU), at most

constexpr std::size_t kMiB = std::size_t{1} << 20;

// A task's frame memory: the frame (a sheet's cells are drawn one after another at the same
// size: the largest of them) and its images until encoded (the read-back image and the PNG; a
// sheet's cells, the composed sheet and its PNG).
struct MemoryNeed {
  std::size_t frame = 0, images = 0;
  std::size_t total() const { return frame + images; }
};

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

// Every style and preset at the web client's sizes: its drag previews (224x168, one sample)
// and its default image (640x480, the default samples). llvmpipe builds shader variants per
// program and state, and a first frame at a size pays for fresh framebuffer memory; the
// renderer keeps the last few targets, so the sizes clients use are the ones worth warming.
std::vector<RenderJob> warmupJobs() {
  const std::vector<std::string> names = styleAndPresetNames();
  std::vector<RenderJob> jobs;
  for (const auto& [width, height, samples] :
       {std::tuple{224, 168, 1}, std::tuple{640, 480, RenderJob{}.samples}})
    for (const std::string& name : names) {
      RenderJob job;
      job.style = name;
      job.width = width;
      job.height = height;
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

RenderPool::RenderPool(RenderPoolOptions options)
    : capacity_(options.queueCapacity),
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
  if (stopping_ || queued() >= capacity_) return false;
  const bool cheap = isCheap(task);
  (cheap ? cheap_ : heavy_)
      .push_back(Item{std::move(task), std::move(done), std::chrono::steady_clock::now()});
  wake_.notify_one();
  return true;
}

bool RenderPool::takeNext(Item& item) {
  // Cheap jobs first, but while heavy ones wait, every kCheapPerHeavy-th pick is heavy: neither
  // lane starves, whatever the machine's speed.
  constexpr int kCheapPerHeavy = 4;
  const bool heavyTurn = !heavy_.empty() && (cheap_.empty() || cheapStreak_ >= kCheapPerHeavy);
  std::deque<Item>& lane = heavyTurn ? heavy_ : cheap_;
  if (lane.empty()) return false;
  cheapStreak_ = heavyTurn ? 0 : cheapStreak_ + 1;
  // The oldest job of the client served longest ago (never served: 0); ties go to the oldest.
  auto pick = lane.begin();
  std::uint64_t pickServed = UINT64_MAX;
  for (auto it = lane.begin(); it != lane.end(); ++it) {
    const auto known = lastServed_.find(it->task.client);
    const std::uint64_t served = known == lastServed_.end() ? 0 : known->second;
    if (served < pickServed) {
      pick = it;
      pickServed = served;
      if (served == 0) break;
    }
  }
  item = std::move(*pick);
  lane.erase(pick);
  lastServed_[item.task.client] = ++picks_;
  // Forget clients that have nothing queued once there are many (the map stays small).
  if (lastServed_.size() > 4 * capacity_) {
    std::map<std::string, std::uint64_t> waiting;
    for (const std::deque<Item>* l : {&cheap_, &heavy_})
      for (const Item& i : *l) waiting[i.task.client] = lastServed_[i.task.client];
    lastServed_ = std::move(waiting);
  }
  return true;
}

std::size_t RenderPool::queueDepth() const {
  std::lock_guard lock(mutex_);
  return queued();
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

void RenderPool::workerLoop(std::promise<GlInfo> ready, GlContextOptions gl) {
  std::unique_ptr<GlContext> context;
  std::unique_ptr<Renderer> renderer;
  try {
    context = GlContext::create(gl);
    renderer = std::make_unique<Renderer>(*context);
    // Nothing to warm: warm as soon as the context exists (before the constructor returns,
    // so health never reports a cold worker that is ready).
    if (options_.warmup.empty()) ++warm_;
    ready.set_value(context->info());
  } catch (...) {
    ready.set_exception(std::current_exception());
    return;
  }
  if (!options_.warmup.empty()) {
    const auto sphere = makeSphereScene(24, 48);
    for (const RenderJob& job : options_.warmup) {
      {
        std::lock_guard lock(mutex_);
        if (stopping_) break;
      }
      try {
        renderer->render(*sphere, job);
      } catch (const std::exception& e) {
        // The style may fail for real requests too: say so, and health reports the count.
        ++warmupFailures_;
        std::fprintf(stderr, "atelier: warm-up of %s at %dx%d failed: %s\n", job.style.c_str(),
                     job.width, job.height, e.what());
      }
    }
    renderer->forget(sphere->id);
    ++warm_;
  }
  std::deque<std::pair<std::uint64_t, std::shared_ptr<const Scene>>> uploaded;  // most recent last
  std::size_t rssAtStart = residentBytes();  // when this worker's context was ready
  // Frame memory this worker has taken from the budget: its kept targets between jobs.
  renderer->releaseRetained(keepPerWorker_);
  std::size_t held = renderer->retainedBytes();
  if (!memory_.tryTake(held)) {
    renderer->releaseRetained(0);
    held = 0;
  }
  std::uint64_t releasesSeen = 0;
  for (;;) {
    Item item;
    bool abandon = false;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || queued() > 0 || releasesAsked_ != releasesSeen; });
      if (!stopping_ && queued() == 0) {
        // Idle, and another worker waits for frame memory: give back the targets kept for
        // reuse (GL calls on this thread, which owns them).
        releasesSeen = releasesAsked_;
        lock.unlock();
        renderer->releaseRetained(0);
        memory_.give(held);
        held = 0;
        continue;
      }
      releasesSeen = releasesAsked_;
      if (!takeNext(item)) break;  // stopping and drained
      abandon = std::chrono::steady_clock::now() >= abandonAfter_;
    }
    const auto start = std::chrono::steady_clock::now();
    auto outcome = std::make_shared<RenderOutcome>();
    outcome->queueMs = msBetween(item.queued, start);
    const bool gone = item.task.unwanted();
    if (abandon || gone || start > item.task.deadline) {
      outcome->shuttingDown = abandon;
      outcome->abandoned = !abandon && gone;
      outcome->superseded = outcome->abandoned && item.task.wasSuperseded();
      outcome->timedOut = !abandon && !gone;
      deliver(item.done, std::move(*outcome));
      continue;
    }
    // A job that would be cut off at its deadline is not started: the worker takes one that
    // can finish (under overload, the images per minute stay near what one client gets).
    if (const auto ms = costs_.expectMs(costStyle(item.task), item.task.scene->stats.triangles,
                                        costPixels(item.task));
        ms && start + std::chrono::duration<double, std::milli>(*ms) > item.task.deadline) {
      outcome->tooLate = true;
      outcome->expectedMs = *ms;
      deliver(item.done, std::move(*outcome));
      continue;
    }
    // Keep the scene alive while its GPU copy exists; forget the oldest beyond the budget
    // (never the one about to be drawn).
    const std::uint64_t id = item.task.scene->id;
    auto known = std::find_if(uploaded.begin(), uploaded.end(),
                              [&](const auto& e) { return e.first == id; });
    if (known != uploaded.end()) uploaded.erase(known);
    uploaded.emplace_back(id, item.task.scene);
    std::size_t sceneBytes = 0;
    for (const auto& [_, scene] : uploaded) sceneBytes += scene->bytes();
    while (uploaded.size() > 1 &&
           (uploaded.size() > kScenesPerContext || sceneBytes > options_.sceneBytesPerWorker)) {
      sceneBytes -= uploaded.front().second->bytes();
      renderer->forget(uploaded.front().first);
      uploaded.pop_front();
    }
    const bool heavy = !isCheap(item.task);
    renderItem(*renderer, item, start, held);
    // llvmpipe keeps memory of its own after frames of large meshes at large sizes (hundreds
    // of MB per context, not ours to free): the worker starts a fresh context when the process
    // is past the limit, or when nothing waits and it grew by more than kRegrowth since this
    // context began (so memory returns after a burst, at the price of recompiled shaders).
    constexpr std::size_t kRegrowth = 256 * kMiB;
    const std::size_t rss = heavy ? residentBytes() : 0;
    const bool idle = heavy && queueDepth() == 0;
    if (heavy && options_.recycleAboveBytes > 0 &&
        (rss > options_.recycleAboveBytes || (idle && rss > rssAtStart + kRegrowth))) {
      memory_.give(held);
      held = 0;
      for (const auto& e : uploaded) renderer->forget(e.first);
      uploaded.clear();
      renderer.reset();
      context.reset();
      while (!context) {
        try {
          context = GlContext::create(gl);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "atelier: a worker could not restart its GL context: %s\n",
                       e.what());
          std::this_thread::sleep_for(std::chrono::seconds(1));
        }
      }
      renderer = std::make_unique<Renderer>(*context);
      ++recycles_;
      rssAtStart = residentBytes();
    }
  }
  // Contexts die on their own thread, before the thread ends (never inside exit()).
  memory_.give(held);
  uploaded.clear();
  renderer.reset();
  context.reset();
}

void RenderPool::renderItem(Renderer& renderer, Item& item,
                            std::chrono::steady_clock::time_point start, std::size_t& held) {
  auto outcome = std::make_shared<RenderOutcome>();
  outcome->queueMs = msBetween(item.queued, start);
  RenderTask& task = item.task;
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
  // Takes what the frame needs beyond what this worker holds; when that is not free now,
  // gives back the kept targets first (so waiting workers hold nothing and cannot deadlock)
  // and waits until the task's deadline.
  const auto reserve = [&](std::size_t bytes) {
    if (bytes <= held) return true;
    if (memory_.tryTake(bytes - held)) {
      held = bytes;
      return true;
    }
    renderer.releaseRetained(0);
    memory_.give(held);
    held = 0;
    {  // idle workers give back what they keep (a big render on an idle server waited for it)
      std::lock_guard lock(mutex_);
      ++releasesAsked_;
    }
    wake_.notify_all();
    // A heavy job waiting for memory steps aside when a cheap one arrives (requeued below):
    // a waiting worker must not starve the small jobs the other one cannot take.
    const bool heavy = !isCheap(task);
    const bool taken = memory_.take(bytes, task.deadline, [&] {
      std::lock_guard lock(mutex_);
      return stopping_ || task.unwanted() || (heavy && !cheap_.empty());
    });
    if (taken) held = bytes;
    return taken;
  };
  if (!reserve(need.total())) {
    {
      std::lock_guard lock(mutex_);
      outcome->shuttingDown = stopping_;
      const bool gone = task.unwanted();
      if (!stopping_ && !gone && std::chrono::steady_clock::now() < task.deadline) {
        heavy_.push_front(std::move(item));  // a cheap job came first: back to the lane's head
        wake_.notify_one();
        return;
      }
    }
    outcome->abandoned = !outcome->shuttingDown && task.unwanted();
    outcome->superseded = outcome->abandoned && task.wasSuperseded();
    outcome->timedOut = !outcome->shuttingDown && !outcome->abandoned;
    return deliver(item.done, std::move(*outcome));
  }
  Image image;
  for (int attempt = 0;; ++attempt) {
    renderer.limitFrameBytes(held - need.images);
    try {
      RenderResult r = task.sheetStyles.empty()
                           ? renderer.render(*task.scene, task.job, task.deadline)
                           : renderer.renderSheet(*task.scene, task.job, task.sheetStyles,
                                                  task.sheetColumns, task.deadline);
      outcome->readbackMs = r.timings.readbackMs;
      outcome->samplesUsed = r.samplesUsed;
      image = std::move(r.image);
      outcome->error.reset();
    } catch (const Error& e) {
      outcome->error = e;
    } catch (const std::bad_alloc&) {
      outcome->error = Error(ErrorCode::kLimitExceeded, "the render ran out of memory");
    } catch (const std::exception& e) {
      outcome->error = Error(ErrorCode::kInternal, e.what());
    } catch (...) {
      outcome->error = Error(ErrorCode::kInternal, "unknown failure in the renderer");
    }
    // A style that needed more than its measured footprint (parameters that add passes) is
    // drawn once more with room for the worst case, when that fits.
    if (attempt > 0 || !outcome->error || !renderer.lastRenderHitFrameLimit()) break;
    const MemoryNeed worst = memoryNeed(renderer, task, Sizing::kWorstCase);
    if (worst.total() > memory_.capacity() || !reserve(worst.total())) break;
    need = worst;
  }
  outcome->renderMs = msBetween(start, std::chrono::steady_clock::now()) - outcome->readbackMs;

  // Keep at most keepPerWorker_ of targets; the images' share goes with them to the encoder.
  renderer.releaseRetained(keepPerWorker_);
  const std::size_t kept = std::min(renderer.retainedBytes(), held);
  const std::size_t images = outcome->error ? 0 : std::min(need.images, held - kept);
  const std::size_t freed = held - kept - images;
  memory_.give(freed);
  held = kept;
  // glibc keeps freed heap pages of mid-sized blocks; hand large frees back to the system.
  if (freed >= 64 * kMiB) malloc_trim(0);
  if (outcome->error) return deliver(item.done, std::move(*outcome));

  auto shared = std::make_shared<Image>(std::move(image));
  {
    std::lock_guard lock(encodeMutex_);
    encodeQueue_.push_back([this, outcome, done = std::move(item.done), shared, images,
                            encoding = task.encoding, raw = task.rawImage, style = costStyle(task),
                            triangles = task.scene->stats.triangles,
                            pixels = costPixels(task)]() mutable {
      const auto t = std::chrono::steady_clock::now();
      try {
        if (raw)
          outcome->image = std::move(*shared);
        else
          outcome->encoded = encodeImage(*shared, encoding);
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
      memory_.give(images);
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
