#include "render_pool.hpp"

#include "atelier/clock.hpp"

#include <cstdio>
#include <map>
#include <tuple>

#include "atelier/png.hpp"
#include "atelier/renderer.hpp"
#include "atelier/styles.hpp"

namespace atelier::server {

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

constexpr std::size_t kScenesPerContext = 16;  // GPU copies kept per worker (LRU)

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

std::unique_ptr<RenderPool> makeRenderPool(const ServerOptions& o) {
  GlContextOptions gl;
  gl.device = o.gpu;
  return std::make_unique<RenderPool>(o.workers, o.encoders, o.queue, gl,
                                      o.warmup ? warmupJobs() : std::vector<RenderJob>{});
}

RenderPool::RenderPool(int workers, int encoders, std::size_t queueCapacity, GlContextOptions gl,
                       std::vector<RenderJob> warmup)
    : capacity_(queueCapacity), warmup_(std::move(warmup)) {
  for (int i = 0; i < std::max(1, workers); ++i) {
    std::promise<GlInfo> ready;
    std::future<GlInfo> info = ready.get_future();
    GlContextOptions mine = gl;
    mine.slot = i;  // distinct software displays render in parallel
    workers_.emplace_back(&RenderPool::workerLoop, this, std::move(ready), mine);
    try {
      glInfo_ = info.get();
    } catch (...) {
      shutdown();
      throw;
    }
  }
  for (int i = 0; i < std::max(1, encoders); ++i)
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
  item = std::move(lane.front());
  lane.pop_front();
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
    if (warmup_.empty()) ++warm_;
    ready.set_value(context->info());
  } catch (...) {
    ready.set_exception(std::current_exception());
    return;
  }
  if (!warmup_.empty()) {
    const auto sphere = makeSphereScene(24, 48);
    for (const RenderJob& job : warmup_) {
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
  for (;;) {
    Item item;
    bool abandon = false;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || queued() > 0; });
      if (!takeNext(item)) break;  // stopping and drained
      abandon = std::chrono::steady_clock::now() >= abandonAfter_;
    }
    const auto start = std::chrono::steady_clock::now();
    auto outcome = std::make_shared<RenderOutcome>();
    outcome->queueMs = msBetween(item.queued, start);
    const bool gone = item.task.clientGone && item.task.clientGone->load();
    if (abandon || gone || start > item.task.deadline) {
      outcome->shuttingDown = abandon;
      outcome->abandoned = !abandon && gone;
      outcome->timedOut = !abandon && !gone;
      deliver(item.done, std::move(*outcome));
      continue;
    }
    // Keep the scene alive while its GPU copy exists; forget the oldest beyond the budget.
    const std::uint64_t id = item.task.scene->id;
    auto known = std::find_if(uploaded.begin(), uploaded.end(),
                              [&](const auto& e) { return e.first == id; });
    if (known != uploaded.end()) uploaded.erase(known);
    uploaded.emplace_back(id, item.task.scene);
    if (uploaded.size() > kScenesPerContext) {
      renderer->forget(uploaded.front().first);
      uploaded.pop_front();
    }
    Image image;
    try {
      RenderResult r =
          item.task.sheetStyles.empty()
              ? renderer->render(*item.task.scene, item.task.job, item.task.deadline)
              : renderer->renderSheet(*item.task.scene, item.task.job, item.task.sheetStyles,
                                      item.task.sheetColumns, item.task.deadline);
      outcome->readbackMs = r.timings.readbackMs;
      outcome->samplesUsed = r.samplesUsed;
      image = std::move(r.image);
    } catch (const Error& e) {
      outcome->error = e;
    } catch (const std::bad_alloc&) {
      outcome->error = Error(ErrorCode::kLimitExceeded, "the render ran out of memory");
    } catch (const std::exception& e) {
      outcome->error = Error(ErrorCode::kInternal, e.what());
    } catch (...) {
      outcome->error = Error(ErrorCode::kInternal, "unknown failure in the renderer");
    }
    outcome->renderMs = msBetween(start, std::chrono::steady_clock::now()) - outcome->readbackMs;
    if (outcome->error) {
      deliver(item.done, std::move(*outcome));
      continue;
    }
    auto shared = std::make_shared<Image>(std::move(image));
    {
      std::lock_guard lock(encodeMutex_);
      encodeQueue_.push_back([outcome, done = std::move(item.done), shared] {
        const auto t = std::chrono::steady_clock::now();
        try {
          outcome->png = encodePng(*shared);
        } catch (const Error& e) {
          outcome->error = e;
        } catch (const std::bad_alloc&) {
          outcome->error = Error(ErrorCode::kLimitExceeded, "PNG encoding ran out of memory");
        } catch (...) {
          outcome->error = Error(ErrorCode::kInternal, "unknown failure in the PNG encoder");
        }
        outcome->encodeMs = msBetween(t, std::chrono::steady_clock::now());
        deliver(done, std::move(*outcome));
      });
    }
    encodeWake_.notify_one();
  }
  // Contexts die on their own thread, before the thread ends (never inside exit()).
  uploaded.clear();
  renderer.reset();
  context.reset();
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

}  // namespace atelier::server
