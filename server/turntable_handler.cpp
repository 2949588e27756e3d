#include "turntable_handler.hpp"

#include <mutex>
#include <vector>

#include "atelier/animation.hpp"
#include "atelier/clock.hpp"
#include "deadline_timer.hpp"
#include "http/error_response.hpp"
#include "job_request.hpp"
#include "json_response.hpp"
#include "model_store.hpp"
#include "render_service.hpp"
#include "sha256.hpp"

namespace atelier::server {

namespace {

using Clock = std::chrono::steady_clock;

// The frames of one request as they come back, in any order; the first answer wins.
struct Gather {
  http::Responder respond;
  std::mutex mutex;
  std::vector<Image> frames;
  int left = 0;
  bool answered = false;
  std::shared_ptr<std::atomic<int>> inFlight;
  // The first answer (under mutex): the turntable no longer counts as gathering.
  bool claim() {
    if (answered) return false;
    answered = true;
    --*inFlight;
    return true;
  }
};

http::Response animation(std::shared_ptr<const std::string> bytes, const std::string& etag) {
  http::Response r;
  r.contentType = "image/webp";
  r.sharedBody = std::move(bytes);
  r.set("ETag", etag);
  r.set("Cache-Control", "public, max-age=300");
  r.set("Accept-Ranges", "none");
  return r;
}

}  // namespace

TurntableHandler::TurntableHandler(const ServerOptions& options, ModelStore& models,
                                   RenderService& renderer, DeadlineTimer& timer)
    : options_(options),
      models_(models),
      renderer_(renderer),
      timer_(timer),
      cache_(options.turntableCacheMb << 20) {}

void TurntableHandler::handle(const http::Request& req, http::Responder respond) {
  const auto start = Clock::now();
  const TurntableRequest t = parseTurntableRequest(req);
  checkServerLimits(t, options_);
  const ModelRef model = models_.resolve(t.still.job.model);
  nlohmann::json canonical = t.still.canonical;
  canonical["turntable"] = {{"frames", t.frames}, {"fps", t.fps}, {"quality", t.quality}};
  const std::string key = sha256Hex(canonical.dump() + "\n" + model.version);
  const std::string etag = "\"" + key.substr(0, 32) + "\"";
  if (auto hit = cache_.get(key)) {
    if (req.header("if-none-match") == etag) {
      http::Response r;
      r.status = 304;
      r.set("ETag", etag);
      return respond(std::move(r));
    }
    return respond(animation((*hit)->bytes, etag));
  }
  // Frames wait in memory until the last is drawn: only a few turntables at once, and only
  // when the queue has room for all their frames.
  if (++*inFlight_ > kInFlight ||
      renderer_.capacity() - renderer_.queueDepth() < static_cast<std::size_t>(t.frames)) {
    --*inFlight_;
    http::Response r = http::errorResponse(429, "queue_full",
                                           "too many turntables or frames queued; retry shortly");
    r.set("Retry-After", "1");
    return respond(std::move(r));
  }
  auto gather = std::make_shared<Gather>();
  gather->inFlight = inFlight_;
  gather->respond = respond;
  gather->frames.resize(static_cast<std::size_t>(t.frames));
  gather->left = t.frames;
  const auto deadline = start + std::chrono::milliseconds(options_.timeoutMs);
  timer_.at(deadline, [gather, this] {
    std::lock_guard lock(gather->mutex);
    if (!gather->claim()) return;
    gather->respond(http::errorResponse(504, "timeout",
                                        "the turntable did not finish within " +
                                            std::to_string(options_.timeoutMs) +
                                            " ms (--timeout-ms)"));
  });
  const std::shared_ptr<const Scene> scene = models_.scene(model, nullptr, deadline);
  for (int i = 0; i < t.frames; ++i) {
    RenderTask task;
    task.job = t.still.job;
    // Frame N would be frame 0 again: the loop is seamless.
    task.job.camera.azimuth = t.still.job.camera.azimuth + 360.0 * i / t.frames;
    task.scene = scene;
    task.rawImage = true;
    task.deadline = deadline;
    task.clientGone = req.clientGone;
    task.client = req.peer;
    const bool queued = renderer_.submit(std::move(task), [this, gather, i, t, key,
                                                           etag](RenderOutcome out) {
      std::unique_lock lock(gather->mutex);
      if (gather->answered) return;
      if (out.error || out.timedOut || out.abandoned || out.shuttingDown) {
        gather->claim();
        lock.unlock();
        if (out.error) return gather->respond(errorResponseFor(*out.error));
        return gather->respond(
            out.shuttingDown
                ? http::errorResponse(503, "shutting_down", "the server is shutting down")
                : http::errorResponse(504, "timeout", "a frame waited past the deadline"));
      }
      gather->frames[static_cast<std::size_t>(i)] = std::move(out.image);
      if (--gather->left > 0) return;
      gather->claim();
      lock.unlock();
      try {
        AnimationOptions a;
        a.fps = t.fps;
        a.quality = t.quality;
        const std::vector<std::uint8_t> webp = encodeAnimatedWebp(gather->frames, a);
        auto cached = std::make_shared<Cached>(
            Cached{std::make_shared<const std::string>(webp.begin(), webp.end()), etag});
        cache_.put(key, cached, cached->bytes->size());
        gather->frames.clear();
        gather->respond(animation(cached->bytes, etag));
      } catch (const Error& e) {
        gather->respond(errorResponseFor(e));
      }
    });
    if (!queued) {
      std::lock_guard lock(gather->mutex);
      if (!gather->claim()) return;
      http::Response r =
          http::errorResponse(429, "queue_full", "the render queue is full; retry shortly");
      r.set("Retry-After", "1");
      return gather->respond(std::move(r));
    }
  }
}

}  // namespace atelier::server
