#pragma once
// GET/POST /api/v1/render and /api/v1/sheet: the job, its cache key and ETag, the response
// cache, and the render queue with the request's deadline. Only images ever carry an ETag or
// a cacheable Cache-Control.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "atelier/api/server_options.hpp"
#include "atelier/http/router.hpp"
#include "environment_store.hpp"
#include "lru_cache.hpp"
#include "render_streams.hpp"

namespace atelier::engine {
class RenderService;
}  // namespace atelier::engine

namespace atelier {
struct Scene;
}

namespace atelier::server {

class ModelStore;
class EnvironmentStore;
class Metrics;
class DeadlineTimer;

struct CachedResponse {
  std::shared_ptr<const std::string> bytes;  // the encoded image, sent without a copy
  std::string contentType = "image/png";
  std::string etag;
  std::string serverTiming;
  int samples = 1;  // MSAA samples the image was drawn with (X-Atelier-Samples)
};

// Runs work that may block (waiting for a model's import) away from the caller's thread.
using Offload = std::function<void(std::function<void()>)>;

// Cache-Control of an image: "public, max-age=N" (--cache-max-age), or with 0 "no-cache"
// (clients keep it but revalidate by ETag every time).
std::string imageCacheControl(int maxAgeSeconds);

// The key of a response: the canonical job (with its output, sheet or turn), the model's
// content key (every file it reads: Scene::contentKey) and the version of the environment it
// names, if any.
std::string responseKey(const nlohmann::json& canonical, const std::string& modelContent,
                        const std::optional<EnvironmentRef>& environment);

class RenderHandler {
 public:
  // `offload` takes the part of a request that waits for an import; empty: run it in place.
  // `environments` reads the files that jobs name in "environment".
  RenderHandler(const ServerOptions& options, ModelStore& models, EnvironmentStore& environments,
                engine::RenderService& renderer, Metrics& metrics, DeadlineTimer& timer,
                Offload offload = {});
  ~RenderHandler();

  // Answers one render (sheet = false) or sheet request; throws Error / HttpError for a bad
  // request (the caller maps them), answers 429, 503 and 504 itself. Never blocks: a cached
  // image, or a job whose model is loaded, is answered or queued at once (so it may run on an
  // I/O thread); a model still to be imported, or an environment still to be decoded, is
  // waited for through `offload`, within the request's deadline (from Request::received).
  void handle(const http::Request& request, const http::Responder& respond, bool sheet);

  std::size_t cacheBytes() const;

 private:
  struct Pending;
  // Sets p's response key and ETag from the model's content key.
  void keyResponse(Pending& p, const std::string& modelContent) const;
  // Answers p with a 304 or a cached image when it can (true), claiming its race first.
  bool answerFromCache(Pending& p);
  // Queues the render of `p` on `scene` (any thread); answers 429 when the queue is full.
  void submit(const std::shared_ptr<Pending>& p, std::shared_ptr<const Scene> scene,
              double importMs);

  const ServerOptions& options_;
  ModelStore& models_;
  EnvironmentStore& environments_;
  engine::RenderService& renderer_;
  Metrics& metrics_;
  DeadlineTimer& timer_;
  LruCache<std::string, std::shared_ptr<const CachedResponse>> responses_;
  // Keys of every image this server produced recently: a 304 only ever revalidates one.
  LruCache<std::string, bool> produced_;
  RenderStreams streams_;  // X-Atelier-Stream: the latest request of each client's stream
  Offload offload_;
};

}  // namespace atelier::server
