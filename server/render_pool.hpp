#pragma once
// Render workers: each a thread owning its EGL context and Renderer (HTTP threads never touch
// GL), fed by one bounded queue; PNG encoding runs on separate encoder threads so a worker
// renders the next job while the last one is encoded.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "atelier/error.hpp"
#include "atelier/gl_context.hpp"
#include "atelier/render_job.hpp"
#include "atelier/scene.hpp"

namespace atelier::server {

struct RenderTask {
  RenderJob job;
  std::shared_ptr<const Scene> scene;
  std::vector<std::string> sheetStyles;  // non-empty: a labelled sheet of these styles
  int sheetColumns = 0;
  std::chrono::steady_clock::time_point deadline;
};

struct RenderOutcome {
  std::vector<std::uint8_t> png;
  std::optional<Error> error;
  bool timedOut = false;
  double queueMs = 0, renderMs = 0, readbackMs = 0, encodeMs = 0;
  int samplesUsed = 1;
};

class RenderPool {
 public:
  // Starts `workers` threads, each creating its context (`gl`), then rendering each `warmup`
  // job on a small generated sphere before it takes requests (programs compiled, llvmpipe's
  // shader variants built: the first real request of a style then costs what the next ones do).
  // Throws Error(kGlUnavailable) when the first context cannot be created.
  RenderPool(int workers, int encoders, std::size_t queueCapacity, GlContextOptions gl,
             std::vector<RenderJob> warmup = {});
  ~RenderPool();

  // Queues a task; nullopt when the queue is full (the caller answers 429) or the pool is
  // stopping.
  std::optional<std::future<RenderOutcome>> submit(RenderTask task);

  // Stops accepting, finishes every queued job, joins the threads and destroys the contexts
  // on their own threads.
  void shutdown();

  std::size_t queueDepth() const;
  std::size_t capacity() const { return capacity_; }
  int workers() const { return static_cast<int>(workers_.size()); }
  // Workers that have finished their warm-up jobs.
  int warmWorkers() const { return warm_.load(); }
  const GlInfo& glInfo() const { return glInfo_; }

 private:
  struct Item {
    RenderTask task;
    std::promise<RenderOutcome> promise;
    std::chrono::steady_clock::time_point queued;
  };
  void workerLoop(std::promise<GlInfo> ready, GlContextOptions gl);
  void encoderLoop();

  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Item> queue_;
  bool stopping_ = false;

  std::mutex encodeMutex_;
  std::condition_variable encodeWake_;
  std::deque<std::function<void()>> encodeQueue_;
  bool encodeStopping_ = false;

  GlInfo glInfo_;
  std::vector<RenderJob> warmup_;
  std::atomic<int> warm_{0};
  std::vector<std::thread> workers_;
  std::vector<std::thread> encoders_;
};

}  // namespace atelier::server
