#include "turntable_handler.hpp"

#include <mutex>
#include <optional>
#include <vector>

#include "atelier/core/clock.hpp"
#include "atelier/core/sha256.hpp"
#include "atelier/core/turntable.hpp"
#include "atelier/http/error_response.hpp"
#include "atelier/http/negotiation.hpp"
#include "atelier/media/animated_webp.hpp"
#include "atelier/service/render_service.hpp"
#include "deadline_timer.hpp"
#include "job_request.hpp"
#include "json_response.hpp"
#include "model_store.hpp"

namespace atelier::server {

using Clock = std::chrono::steady_clock;

// The frames of one request as they come back, in any order; the first answer wins. Frames
// are fed to the render queue a window at a time (the next one as each comes back), so a
// 360-frame turn is admitted as one job that holds a few queue places, not 360.
struct TurntableGather {
  http::Responder respond;
  std::mutex mutex;
  std::vector<Image> frames;
  int left = 0;  // frames not back yet
  int next = 0;  // the next frame to submit
  bool answered = false;
  std::shared_ptr<std::atomic<int>> inFlight;
  // What each frame's task is made of.
  engine::RenderTask frame;
  double azimuth = 0;
  std::string key, etag;
  // The first answer (under mutex): the turntable no longer counts as gathering.
  bool claim() {
    if (answered) return false;
    answered = true;
    --*inFlight;
    return true;
  }
};

namespace {

// Queue places one turntable holds at once: enough to keep every worker busy.
int windowOf(int frames, int workers) {
  return std::min(frames, std::max(2, 2 * workers));
}

http::Response animation(std::shared_ptr<const std::string> bytes, const std::string& etag,
                         const std::string& cacheControl) {
  http::Response r;
  r.contentType = "image/webp";
  r.sharedBody = std::move(bytes);
  r.set("ETag", etag);
  r.set("Cache-Control", cacheControl);
  r.set("Accept-Ranges", "none");
  return r;
}

}  // namespace

TurntableHandler::TurntableHandler(const ServerOptions& options, ModelStore& models,
                                   EnvironmentStore& environments, engine::RenderService& renderer,
                                   DeadlineTimer& timer, Offload offload)
    : options_(options),
      models_(models),
      environments_(environments),
      renderer_(renderer),
      timer_(timer),
      cache_(options.turntableCacheMb << 20),
      offload_(std::move(offload)) {}

void TurntableHandler::handle(const http::Request& req, const http::Responder& respond) {
  // The deadline counts from the request's arrival.
  const auto start = req.received == Clock::time_point() ? Clock::now() : req.received;
  const TurntableRequest t = parseTurntableRequest(req);
  checkServerLimits(t, options_);
  const ModelRef model = models_.resolve(t.still.job.model);
  std::optional<EnvironmentRef> environment;
  if (!t.still.job.environment.name.empty())
    environment = environments_.resolve(t.still.job.environment.name);
  nlohmann::json canonical = t.still.canonical;
  canonical["turntable"] = {{"frames", t.frames}, {"fps", t.fps}, {"quality", t.quality}};
  const std::optional<std::string> ifNoneMatch = req.header("if-none-match");
  // The key needs the model's content key: known at once when its files are as they were at
  // its last import, else once it is imported (in `begin`).
  std::string key, etag;
  if (const auto content = models_.contentKey(model)) {
    key = responseKey(canonical, *content, environment);
    etag = "\"" + key.substr(0, 32) + "\"";
    if (auto hit = answerFromCache(key, etag, ifNoneMatch)) return respond(std::move(*hit));
  }
  // Frames wait in memory until the last is drawn: only a few turntables at once, and only
  // when the queue has room for a window of their frames.
  const int window = windowOf(t.frames, renderer_.workers());
  if (++*inFlight_ > kInFlight ||
      renderer_.capacity() - renderer_.queueDepth() < static_cast<std::size_t>(window)) {
    --*inFlight_;
    http::Response r = http::errorResponse(429, "queue_full",
                                           "too many turntables or frames queued; retry shortly");
    r.set("Retry-After", "1");
    return respond(std::move(r));
  }
  auto gather = std::make_shared<TurntableGather>();
  gather->inFlight = inFlight_;
  gather->respond = respond;
  gather->frames.resize(static_cast<std::size_t>(t.frames));
  gather->left = t.frames;
  gather->key = key;
  gather->etag = etag;
  const auto deadline = start + std::chrono::milliseconds(options_.timeoutMs);
  timer_.at(deadline, [gather, this] {
    std::lock_guard lock(gather->mutex);
    if (!gather->claim()) return;
    gather->respond(http::errorResponse(504, "timeout",
                                        "the turntable did not finish within " +
                                            std::to_string(options_.timeoutMs) +
                                            " ms (--timeout-ms)"));
  });
  gather->frame.job = t.still.job;
  gather->frame.rawImage = true;
  gather->frame.deadline = deadline;
  gather->frame.clientGone = req.clientGone;
  gather->frame.client = req.peer;
  gather->azimuth = t.still.job.camera.azimuth;
  std::optional<EnvironmentRef> toDecode;
  if (environment) {
    if (auto env = environments_.loaded(*environment))
      gather->frame.job.environment = *env;
    else
      toDecode = environment;
  }
  const auto begin = [this, gather, t, model, window, deadline, toDecode, canonical, environment,
                      ifNoneMatch] {
    try {
      std::optional<JobEnvironment> env;
      if (toDecode) env = environments_.load(*toDecode);
      auto scene = models_.scene(model, nullptr, deadline);
      {
        std::unique_lock lock(gather->mutex);
        if (gather->answered) return;  // the deadline passed during the import
        if (gather->key.empty()) {     // the content is known now: the turn may be made already
          gather->key = responseKey(canonical, scene->contentKey, environment);
          gather->etag = "\"" + gather->key.substr(0, 32) + "\"";
          if (auto hit = answerFromCache(gather->key, gather->etag, ifNoneMatch)) {
            gather->claim();
            lock.unlock();
            return gather->respond(std::move(*hit));
          }
        }
        gather->frame.scene = std::move(scene);
        if (env) gather->frame.job.environment = *env;
      }
      for (int i = 0; i < window; ++i) feed(gather, t);
    } catch (...) {  // answered here, and the turntable's place is given back
      http::Response r = responseForCurrentException("turntable");
      std::unique_lock lock(gather->mutex);
      if (!gather->claim()) return;
      lock.unlock();
      gather->respond(std::move(r));
    }
  };
  // A loaded model is fed at once; one still to be imported (or an environment still to be
  // decoded) is waited for off this thread.
  if ((models_.loadedScene(model) && !toDecode) || !offload_)
    begin();
  else
    offload_(begin);
}

std::optional<http::Response> TurntableHandler::answerFromCache(
    const std::string& key, const std::string& etag,
    const std::optional<std::string>& ifNoneMatch) {
  auto hit = cache_.get(key);
  if (!hit) return std::nullopt;
  if (http::ifNoneMatch(ifNoneMatch, etag)) {
    http::Response r;
    r.status = 304;
    r.set("ETag", etag);
    return r;
  }
  return animation((*hit)->bytes, etag, imageCacheControl(options_.cacheMaxAge));
}

void TurntableHandler::feed(const std::shared_ptr<TurntableGather>& gather,
                            const TurntableRequest& t) {
  int i = 0;
  {
    std::lock_guard lock(gather->mutex);
    if (gather->answered || gather->next >= t.frames) return;
    i = gather->next++;
  }
  submitFrame(gather, t, i);
}

void TurntableHandler::submitFrame(const std::shared_ptr<TurntableGather>& gather,
                                   const TurntableRequest& t, int i) {
  engine::RenderTask task;
  {
    std::lock_guard lock(gather->mutex);
    if (gather->answered) return;
    task = gather->frame;
  }
  // Frame N would be frame 0 again: the loop is seamless.
  task.job.camera.azimuth = turntableAzimuth(gather->azimuth, i, t.frames);
  const bool queued =
      renderer_.submit(std::move(task), [this, gather, i, t](engine::RenderOutcome out) {
        std::unique_lock lock(gather->mutex);
        if (gather->answered) return;
        if (out.error || out.timedOut || out.abandoned || out.shuttingDown || out.tooLate) {
          gather->claim();
          lock.unlock();
          if (out.error) return gather->respond(errorResponseFor(*out.error));
          // The same answers as a still's (RenderHandler::submit).
          if (out.shuttingDown)
            return gather->respond(
                http::errorResponse(503, "shutting_down", "the server is shutting down"));
          if (out.abandoned)
            return gather->respond(
                http::errorResponse(499, "client_closed", "the client closed the connection"));
          if (out.tooLate) {
            http::Response r = http::errorResponse(
                503, "overloaded",
                "a frame would take longer than is left of the deadline; retry shortly");
            r.set("Retry-After", "1");
            return gather->respond(std::move(r));
          }
          return gather->respond(
              http::errorResponse(504, "timeout", "a frame waited past the deadline"));
        }
        gather->frames[static_cast<std::size_t>(i)] = std::move(out.image);
        if (--gather->left > 0) {
          lock.unlock();
          return feed(gather, t);  // this frame's place in the queue goes to the next frame
        }
        gather->claim();
        lock.unlock();
        try {
          AnimationOptions a;
          a.fps = t.fps;
          a.quality = t.quality;
          const std::vector<std::uint8_t> webp = encodeAnimatedWebp(gather->frames, a);
          auto cached = std::make_shared<Cached>(
              Cached{std::make_shared<const std::string>(webp.begin(), webp.end()), gather->etag});
          cache_.put(gather->key, cached, cached->bytes->size());
          gather->frames.clear();
          gather->respond(
              animation(cached->bytes, gather->etag, imageCacheControl(options_.cacheMaxAge)));
        } catch (const Error& e) {
          gather->respond(errorResponseFor(e));
        }
      });
  if (queued) return;
  // Another client took the place meanwhile: this frame again shortly (the deadline's 504
  // ends the turntable if the queue never has room).
  const auto retry = Clock::now() + std::chrono::milliseconds(20);
  if (retry < gather->frame.deadline)
    timer_.at(retry, [this, gather, t, i] { submitFrame(gather, t, i); });
}

}  // namespace atelier::server
