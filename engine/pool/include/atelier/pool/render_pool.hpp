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
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "atelier/core/error.hpp"
#include "atelier/core/render_job.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/gl/gl_context.hpp"
#include "atelier/gl/renderer.hpp"
#include "atelier/service/memory_budget.hpp"
#include "atelier/service/render_costs.hpp"
#include "atelier/service/render_queue.hpp"
#include "atelier/service/render_service.hpp"

namespace atelier::engine {

struct RenderPoolOptions {
  int workers = 2;
  int encoders = 2;
  std::size_t queueCapacity = 64;
  GlContextOptions gl;
  // Rendered by each worker on a small generated sphere before it takes requests (programs
  // compiled, llvmpipe's shader variants built, each style's frame footprint measured).
  std::vector<RenderJob> warmup;
  // Frame memory of all workers together: frames being drawn (scene targets, pass textures),
  // the targets they keep for reuse and images waiting for their PNG encoder. A job waits for
  // its share (until its deadline); one that cannot fit even without MSAA is refused.
  std::size_t frameMemoryBytes = std::size_t{1} << 30;
  // GPU copies of scenes each worker keeps (with llvmpipe: in this process's RAM); the scene a
  // worker draws is kept whatever its size.
  std::size_t sceneBytesPerWorker = std::size_t{128} << 20;
  // After a heavy job, a worker restarts its GL context when this process's resident memory
  // is above this (0 = never): what llvmpipe keeps after huge frames goes with it.
  std::size_t recycleAboveBytes = 0;
};

struct MemoryNeed;  // render_pool.cpp

class RenderPool final : public RenderService {
 public:
  // Starts the workers, each creating its context, then rendering the warm-up jobs before it
  // takes requests. Throws Error(kGlUnavailable) when the first context cannot be created.
  explicit RenderPool(RenderPoolOptions options);
  ~RenderPool() override;

  bool submit(RenderTask task, RenderCallback done) override;
  // Also joins the threads and destroys the contexts on their own threads.
  void shutdown(std::chrono::steady_clock::time_point abandonAfter) override;
  void shutdown() { shutdown(std::chrono::steady_clock::time_point::max()); }

  std::size_t queueDepth() const override;
  std::size_t capacity() const override { return options_.queueCapacity; }
  int workers() const override { return static_cast<int>(workers_.size()); }
  int warmWorkers() const override { return warm_.load(); }
  int warmupFailures() const override { return warmupFailures_.load(); }
  int contextRestarts() const override { return recycles_.load(); }
  int busyWorkers() const override { return busy_.load(); }
  const GlInfo& glInfo() const override { return glInfo_; }
  FrameMemory frameMemory() const override {
    return {memory_.capacity(), memory_.used(), memory_.peak()};
  }

 private:
  // One GL worker: its context, renderer, frame memory and the scenes it keeps on the GPU.
  struct Worker;
  void workerLoop(std::promise<GlInfo> ready, GlContextOptions gl);
  void warmUp(Renderer& renderer);
  // Blocks until there is a render to take (true) or the pool stops with nothing queued
  // (false). An idle worker asked to give back its frame memory does so on the way.
  bool nextRender(Worker& worker, QueuedRender& render, bool& abandon);
  // Renders one task within the frame memory budget: sizes it, reserves its memory (or steps
  // aside for a cheap job), draws, and delivers the outcome or queues the encoding.
  void renderItem(Worker& worker, QueuedRender& item, std::chrono::steady_clock::time_point start);
  // The frame memory for `task` (FrameReservation::reserve): waits until its deadline, or
  // until a cheap job arrives for a heavy one. False: not reserved.
  bool reserve(Worker& worker, const RenderTask& task, std::size_t bytes);
  // Draws the task in its reserved memory (once more with room for the worst case when a
  // style needed more than its measured footprint); sets the outcome's error on failure.
  Image draw(Worker& worker, RenderTask& task, MemoryNeed& need, RenderOutcome& outcome);
  // Queues the encoding; the encoder gives `imagesBytes` of frame memory back and delivers.
  void encode(QueuedRender& item, const std::shared_ptr<RenderOutcome>& outcome, Image image,
              std::size_t imagesBytes);
  // After a heavy job: a fresh GL context when llvmpipe's own memory grew too much.
  void maybeRestartContext(Worker& worker, std::size_t rss, bool idle);
  void encoderLoop();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::uint64_t releasesAsked_ = 0;  // a worker waits for frame memory: idle ones give theirs
  RenderQueue queue_;                // lanes and fairness (render_queue.hpp), under mutex_
  bool stopping_ = false;
  std::chrono::steady_clock::time_point abandonAfter_ =
      std::chrono::steady_clock::time_point::max();

  std::mutex encodeMutex_;
  std::condition_variable encodeWake_;
  std::deque<std::function<void()>> encodeQueue_;
  bool encodeStopping_ = false;

  RenderPoolOptions options_;
  MemoryBudget memory_;
  RenderCosts costs_;  // what jobs take here: jobs that cannot finish in time are not started
  std::size_t keepPerWorker_;  // kept targets each worker may hold between jobs
  GlInfo glInfo_;
  std::atomic<int> warm_{0};
  std::atomic<int> warmupFailures_{0};
  std::atomic<int> recycles_{0};
  std::atomic<int> busy_{0};  // workers between taking a job and handing it to the encoder
  std::vector<std::thread> workers_;
  std::vector<std::thread> encoders_;
};

// A job that takes at most a few tens of milliseconds here: at most 1024x1024 pixels (all
// cells of a sheet, times the samples / 4) of a scene of at most 200,000 triangles.
bool isCheap(const RenderTask& task);

// The render jobs each worker draws before taking requests: every style and preset, with one
// sample and with the default samples (see render_pool.cpp for why not by size).
std::vector<RenderJob> warmupJobs();

}  // namespace atelier::engine
