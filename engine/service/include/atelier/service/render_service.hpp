#pragma once
// What the HTTP side needs from the renderer: a bounded queue of render tasks answered by
// callback. RenderPool is the real one (GL workers); tests and fuzzers give their own.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "atelier/core/error.hpp"
#include "atelier/core/gl_info.hpp"
#include "atelier/core/image.hpp"
#include "atelier/core/render_job.hpp"
#include "atelier/core/render_passes.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/media/image_format.hpp"

namespace atelier::engine {

struct RenderTask {
  RenderJob job;
  std::shared_ptr<const Scene> scene;
  std::vector<std::string> sheetStyles;  // non-empty: a labelled sheet of these styles
  int sheetColumns = 0;
  std::chrono::steady_clock::time_point deadline;  // the render stops at the next pass after it
  std::shared_ptr<const std::atomic<bool>> clientGone;  // set: drop the task if still queued
  // Set when a newer request of the same client and stream (X-Atelier-Stream) arrived: an
  // interactive client wants only its latest view, so this one is dropped if still queued.
  std::shared_ptr<const std::atomic<bool>> superseded;
  std::string client;      // who asked (the peer address): queued jobs are taken fairly among them
  EncodeOptions encoding;  // the image format the encoder writes
  bool rawImage = false;   // answer the RGBA image itself (a turntable's frame), not encoded

  // Nobody wants it any more: its client left, or a newer request superseded it.
  bool unwanted() const {
    return (clientGone && clientGone->load()) || (superseded && superseded->load());
  }
  bool wasSuperseded() const { return superseded && superseded->load(); }
};

// The frame memory budget (--render-memory-mb) and what it holds now / held at most.
struct FrameMemory {
  std::size_t budget = 0, used = 0, peak = 0;
};

// A pass (RenderJob::passes) as a PNG, with what its text chunks say (near, far, legend).
struct EncodedPass {
  RenderPass pass = kPassDepth;
  std::vector<std::uint8_t> png;
  std::vector<std::pair<std::string, std::string>> text;
};

struct RenderOutcome {
  std::vector<std::uint8_t> encoded;  // the image in the task's format
  std::vector<EncodedPass> passes;    // the job's passes, in passesOf order
  std::vector<PassImage> rawPasses;   // between the render and the encoder (then empty)
  Image image;                        // with RenderTask::rawImage, instead
  std::optional<Error> error;
  bool timedOut = false;      // still queued at its deadline: never rendered
  bool shuttingDown = false;  // still queued when the shutdown grace ran out
  bool abandoned = false;     // still queued when nobody wanted it any more: never rendered
  bool superseded = false;    // ... because a newer request of its stream arrived
  // Not started: what is left of its deadline is shorter than such a job takes here (its
  // style's measured cost per pixel), so rendering it would only be cut off.
  bool tooLate = false;
  double expectedMs = 0;  // with tooLate: what it would have taken
  double queueMs = 0, renderMs = 0, readbackMs = 0, encodeMs = 0;
  int samplesUsed = 1;
};

using RenderCallback = std::function<void(RenderOutcome)>;

class RenderService {
 public:
  virtual ~RenderService() = default;
  // Queues a task; `done` is called exactly once, on a worker or encoder thread. Returns false
  // (and never calls `done`) when the queue is full or the service is stopping.
  virtual bool submit(RenderTask task, RenderCallback done) = 0;
  // Stops accepting and finishes queued tasks; tasks still queued at `abandonAfter` are
  // answered with shuttingDown. Returns when the workers are gone.
  virtual void shutdown(std::chrono::steady_clock::time_point abandonAfter) = 0;

  virtual std::size_t queueDepth() const = 0;
  virtual std::size_t capacity() const = 0;
  virtual int workers() const = 0;
  virtual int warmWorkers() const = 0;     // workers done with their warm-up
  virtual int warmupFailures() const = 0;  // warm-up renders that failed (logged)
  virtual const GlInfo& glInfo() const = 0;
  virtual FrameMemory frameMemory() const { return {}; }
  virtual int contextRestarts() const { return 0; }  // workers that restarted their GL context
  virtual int busyWorkers() const { return 0; }      // workers drawing a job now
};

}  // namespace atelier::engine
