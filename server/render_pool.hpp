#pragma once
// Render workers: each a thread owning its EGL context and Renderer (HTTP threads never touch
// GL), fed by one bounded queue in two lanes (cheap jobs first, see isCheap); PNG encoding runs on
// separate encoder threads so a worker renders the next job while the last one is encoded.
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
#include "render_service.hpp"
#include "server_options.hpp"

namespace atelier::server {

class RenderPool final : public RenderService {
 public:
  // Starts `workers` threads, each creating its context (`gl`), then rendering each `warmup`
  // job on a small generated sphere before it takes requests (programs compiled, llvmpipe's
  // shader variants built: the first real request of a style then costs what the next ones do).
  // Throws Error(kGlUnavailable) when the first context cannot be created.
  RenderPool(int workers, int encoders, std::size_t queueCapacity, GlContextOptions gl,
             std::vector<RenderJob> warmup = {});
  ~RenderPool();

  bool submit(RenderTask task, RenderCallback done) override;
  // Also joins the threads and destroys the contexts on their own threads.
  void shutdown(std::chrono::steady_clock::time_point abandonAfter) override;
  void shutdown() { shutdown(std::chrono::steady_clock::time_point::max()); }

  std::size_t queueDepth() const override;
  std::size_t capacity() const override { return capacity_; }
  int workers() const override { return static_cast<int>(workers_.size()); }
  int warmWorkers() const override { return warm_.load(); }
  int warmupFailures() const override { return warmupFailures_.load(); }
  const GlInfo& glInfo() const override { return glInfo_; }

 private:
  struct Item {
    RenderTask task;
    RenderCallback done;
    std::chrono::steady_clock::time_point queued;
  };
  void workerLoop(std::promise<GlInfo> ready, GlContextOptions gl);
  void encoderLoop();

  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  // Two lanes: cheap jobs (isCheap) go first, so a small render never waits behind a queue of
  // heavy ones; while heavy ones wait, every fifth pick is heavy (takeNext).
  std::deque<Item> cheap_, heavy_;
  int cheapStreak_ = 0;  // cheap jobs taken since the last heavy one
  std::size_t queued() const { return cheap_.size() + heavy_.size(); }
  bool takeNext(Item& item);  // under mutex_
  bool stopping_ = false;
  std::chrono::steady_clock::time_point abandonAfter_ =
      std::chrono::steady_clock::time_point::max();

  std::mutex encodeMutex_;
  std::condition_variable encodeWake_;
  std::deque<std::function<void()>> encodeQueue_;
  bool encodeStopping_ = false;

  GlInfo glInfo_;
  std::vector<RenderJob> warmup_;
  std::atomic<int> warm_{0};
  std::atomic<int> warmupFailures_{0};
  std::vector<std::thread> workers_;
  std::vector<std::thread> encoders_;
};

// A job that takes at most a few tens of milliseconds here: at most 1024x1024 pixels (all
// cells of a sheet, times the samples / 4) of a scene of at most 200,000 triangles.
bool isCheap(const RenderTask& task);

// The render jobs each worker draws before taking requests: every style and preset at the
// web client's sizes.
std::vector<RenderJob> warmupJobs();

// The pool `atelier serve` runs: --workers GL workers on --gpu, --encoders, --queue, warm-up
// unless --no-warmup. Throws Error(kGlUnavailable) when no context can be created.
std::unique_ptr<RenderPool> makeRenderPool(const ServerOptions& options);

}  // namespace atelier::server
