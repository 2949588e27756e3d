#pragma once
// GET/POST /api/v1/turntable: the frames of one turn rendered as separate jobs on the render
// queue (the workers share them), fed a window at a time (a 360-frame turn holds a few queue
// places), gathered and encoded as an animated WebP, cached and ETagged like stills. At most
// kInFlight turntables are gathered at once: their frames wait in memory.
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "atelier/api/server_options.hpp"
#include "atelier/http/router.hpp"
#include "lru_cache.hpp"
#include "render_handler.hpp"

namespace atelier::engine {
class RenderService;
}  // namespace atelier::engine

namespace atelier::server {

struct TurntableGather;
struct TurntableRequest;
class ModelStore;
class EnvironmentStore;
class DeadlineTimer;

class TurntableHandler {
 public:
  static constexpr int kInFlight = 2;

  // `offload` takes the wait for a model's import (RenderHandler's); empty: in place.
  TurntableHandler(const ServerOptions& options, ModelStore& models, EnvironmentStore& environments,
                   engine::RenderService& renderer, DeadlineTimer& timer, Offload offload = {});

  // Answers one request; throws Error / HttpError for a bad one (the caller maps them) and
  // answers 429 (queue or turntables full), 503 and 504 itself. Never blocks (a cached
  // turntable or a loaded model's frames at once; an import through `offload`).
  void handle(const http::Request& request, const http::Responder& respond);

 private:
  // A 304 (when If-None-Match names `etag`) or the cached turntable, when `key` is cached.
  std::optional<http::Response> answerFromCache(const std::string& key, const std::string& etag,
                                                const std::optional<std::string>& ifNoneMatch);
  // Submits the turntable's next frame, if any is left.
  void feed(const std::shared_ptr<TurntableGather>& gather, const TurntableRequest& t);
  // Submits frame `i`; again shortly when the queue is full.
  void submitFrame(const std::shared_ptr<TurntableGather>& gather, const TurntableRequest& t,
                   int i);

  struct Cached {
    std::shared_ptr<const std::string> bytes;  // sent without a copy to every reader
    std::string etag;
  };
  const ServerOptions& options_;
  ModelStore& models_;
  EnvironmentStore& environments_;
  engine::RenderService& renderer_;
  DeadlineTimer& timer_;
  LruCache<std::string, std::shared_ptr<const Cached>> cache_;
  std::shared_ptr<std::atomic<int>> inFlight_ = std::make_shared<std::atomic<int>>(0);
  Offload offload_;
};

}  // namespace atelier::server
