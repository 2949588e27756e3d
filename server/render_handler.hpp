#pragma once
// GET/POST /api/v1/render and /api/v1/sheet: the job, its cache key and ETag, the response
// cache, and the render queue with the request's deadline. Only images ever carry an ETag or
// a cacheable Cache-Control.
#include <memory>
#include <string>

#include "http/router.hpp"
#include "lru_cache.hpp"
#include "render_streams.hpp"
#include "server_options.hpp"

namespace atelier::server {

class ModelStore;
class RenderService;
class Metrics;
class DeadlineTimer;

struct CachedResponse {
  std::shared_ptr<const std::string> bytes;  // the encoded image, sent without a copy
  std::string contentType = "image/png";
  std::string etag;
  std::string serverTiming;
  int samples = 1;  // MSAA samples the image was drawn with (X-Atelier-Samples)
};

class RenderHandler {
 public:
  RenderHandler(const ServerOptions& options, ModelStore& models, RenderService& renderer,
                Metrics& metrics, DeadlineTimer& timer);
  ~RenderHandler();

  // Answers one render (sheet = false) or sheet request; throws Error / HttpError for a bad
  // request (the caller maps them), answers 429, 503 and 504 itself.
  void handle(const http::Request& request, http::Responder respond, bool sheet);

  std::size_t cacheBytes() const;

 private:
  const ServerOptions& options_;
  ModelStore& models_;
  RenderService& renderer_;
  Metrics& metrics_;
  DeadlineTimer& timer_;
  LruCache<std::string, std::shared_ptr<const CachedResponse>> responses_;
  // Keys of every image this server produced recently: a 304 only ever revalidates one.
  LruCache<std::string, bool> produced_;
  RenderStreams streams_;  // X-Atelier-Stream: the latest request of each client's stream
};

}  // namespace atelier::server
