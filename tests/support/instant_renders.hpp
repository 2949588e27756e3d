#pragma once
// A RenderService without GL: answers every task at once with a 2x2 image (or, for seeds that
// are multiples of 3, a render error), so the HTTP side runs in unit tests and fuzzers.
#include <atomic>
#include <cstdint>

#include "atelier/media/image_format.hpp"
#include "atelier/service/render_service.hpp"

namespace atelier::test {

class InstantRenders final : public engine::RenderService {
 public:
  bool submit(engine::RenderTask task, engine::RenderCallback done) override {
    ++submitted;
    lastEnvironmentKey = task.job.environment.image ? task.job.environment.key : 0;
    engine::RenderOutcome out;
    if (task.job.seed % 3 == 0) {
      out.error = Error(ErrorCode::kLimitExceeded, "pretend the render ran out of memory");
    } else {
      Image image(2, 2);
      // The seed and the azimuth show in the pixels: a turntable's frames differ.
      image.rgba.assign(16, static_cast<std::uint8_t>(task.job.seed + task.job.camera.azimuth));
      if (task.rawImage)
        out.image = image;
      else
        out.encoded = encodeImage(image, task.encoding);
    }
    done(std::move(out));
    return true;
  }
  void shutdown(std::chrono::steady_clock::time_point) override {}
  std::size_t queueDepth() const override { return queued; }
  std::size_t capacity() const override { return 8; }
  int workers() const override { return 1; }
  int warmWorkers() const override { return warm; }
  int warmupFailures() const override { return failures; }
  const GlInfo& glInfo() const override { return info; }

  std::atomic<int> submitted{0};
  // environmentKey of the last task's environment image; 0 when it had none.
  std::atomic<std::uint64_t> lastEnvironmentKey{0};
  // What the pool reports, set by readiness tests.
  std::atomic<std::size_t> queued{0};
  std::atomic<int> warm{1}, failures{0};
  GlInfo info;  // set before the server is built (read without a lock)
};

}  // namespace atelier::test
