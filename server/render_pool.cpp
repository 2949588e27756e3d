#include "render_pool.hpp"

#include <map>

#include "atelier/png.hpp"
#include "atelier/renderer.hpp"
#include "atelier/sheet.hpp"

namespace atelier::server {

namespace {

double msBetween(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

constexpr std::size_t kScenesPerContext = 16;  // GPU copies kept per worker (LRU)

}  // namespace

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

std::optional<std::future<RenderOutcome>> RenderPool::submit(RenderTask task) {
  std::lock_guard lock(mutex_);
  if (stopping_ || queue_.size() >= capacity_) return std::nullopt;
  Item item{std::move(task), {}, std::chrono::steady_clock::now()};
  std::future<RenderOutcome> f = item.promise.get_future();
  queue_.push_back(std::move(item));
  wake_.notify_one();
  return f;
}

std::size_t RenderPool::queueDepth() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

void RenderPool::shutdown() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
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
      } catch (const std::exception&) {
        // A warm-up failure only means the first real request pays the first-use cost.
      }
    }
    renderer->forget(sphere->id);
  }
  ++warm_;
  std::deque<std::pair<std::uint64_t, std::shared_ptr<const Scene>>> uploaded;  // most recent last
  for (;;) {
    Item item;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) break;  // stopping and drained
      item = std::move(queue_.front());
      queue_.pop_front();
    }
    const auto start = std::chrono::steady_clock::now();
    auto outcome = std::make_shared<RenderOutcome>();
    outcome->queueMs = msBetween(item.queued, start);
    if (start > item.task.deadline) {
      outcome->timedOut = true;
      item.promise.set_value(std::move(*outcome));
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
      if (item.task.sheetStyles.empty()) {
        RenderResult r = renderer->render(*item.task.scene, item.task.job);
        outcome->readbackMs = r.timings.readbackMs;
        outcome->samplesUsed = r.samplesUsed;
        image = std::move(r.image);
      } else {
        std::vector<SheetCell> cells;
        for (const std::string& style : item.task.sheetStyles) {
          RenderJob job = item.task.job;
          job.style = style;
          job.params.clear();
          RenderResult r = renderer->render(*item.task.scene, job);
          outcome->readbackMs += r.timings.readbackMs;
          cells.push_back({style, std::move(r.image)});
        }
        image = composeSheet(cells, item.task.sheetColumns, item.task.job.background);
      }
    } catch (const Error& e) {
      outcome->error = e;
    } catch (const std::exception& e) {
      outcome->error = Error(ErrorCode::kInternal, e.what());
    }
    outcome->renderMs = msBetween(start, std::chrono::steady_clock::now()) - outcome->readbackMs;
    if (outcome->error) {
      item.promise.set_value(std::move(*outcome));
      continue;
    }
    auto promise = std::make_shared<std::promise<RenderOutcome>>(std::move(item.promise));
    auto shared = std::make_shared<Image>(std::move(image));
    {
      std::lock_guard lock(encodeMutex_);
      encodeQueue_.push_back([outcome, promise, shared] {
        const auto t = std::chrono::steady_clock::now();
        try {
          outcome->png = encodePng(*shared);
        } catch (const Error& e) {
          outcome->error = e;
        }
        outcome->encodeMs = msBetween(t, std::chrono::steady_clock::now());
        promise->set_value(std::move(*outcome));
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
