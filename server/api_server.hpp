#pragma once
// The HTTP API (/api/v1/...), /metrics and the web client, over cpp-httplib.
#include <atomic>
#include <chrono>
#include <memory>
#include <string>

#include "server_options.hpp"

namespace httplib {
class Server;
}

namespace atelier::server {

class ModelStore;
class RenderPool;
class Metrics;
struct CachedResponse;
template <typename K, typename V>
class LruCache;

class ApiServer {
 public:
  // Opens the models, starts the render workers (creating their GL contexts) and registers the
  // routes. Throws Error(kInvalidArgument) for bad options, Error(kGlUnavailable) without GL.
  explicit ApiServer(ServerOptions options);
  ~ApiServer();

  // Binds the listening socket; returns the port (useful with port 0). Throws Error(kIo).
  int bind();
  // Serves until stop(); returns false when listening failed.
  bool listen();
  // Graceful shutdown (any thread): new requests get 503, the listener closes, in-flight
  // requests finish (httplib waits for its handler threads), then the render queue drains and
  // the workers destroy their contexts.
  void stop();

  const ServerOptions& options() const { return options_; }

 private:
  void routes();
  ServerOptions options_;
  std::unique_ptr<httplib::Server> http_;
  std::unique_ptr<ModelStore> models_;
  std::unique_ptr<RenderPool> pool_;
  std::unique_ptr<Metrics> metrics_;
  std::unique_ptr<LruCache<std::string, std::shared_ptr<const CachedResponse>>> responses_;
  std::atomic<bool> stopping_{false};
  std::chrono::steady_clock::time_point started_;
};

}  // namespace atelier::server
