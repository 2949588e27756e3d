#pragma once
// The HTTP API (/api/v1/...), /metrics and the web client: the application the transport
// (http/http_server) serves. Decides, for each request head, whether it may go on (shutdown,
// token, route, body limit), runs the route's handler, and logs and counts every response.
#include <atomic>
#include <chrono>
#include <memory>
#include <string>

#include "atelier/api/server_options.hpp"
#include "atelier/http/application.hpp"
#include "atelier/service/render_service.hpp"

namespace atelier::engine {
class ImporterPool;
}  // namespace atelier::engine

namespace atelier::http {
class HttpServer;
}

namespace atelier::server {

class ModelStore;
class EnvironmentStore;
class RenderHandler;
class TurntableHandler;
class Metrics;
class DeadlineTimer;
struct ApiContext;

class ApiServer final : public http::Application {
 public:
  // Opens the models and serves renders with `renderer` (makeRenderPool's GL workers, or a
  // GL-free one in tests and fuzzers). Throws Error(kInvalidArgument) for bad options.
  ApiServer(ServerOptions options, std::unique_ptr<engine::RenderService> renderer);
  ~ApiServer() override;

  // Binds the listening socket; returns the port (useful with port 0). Throws Error(kIo).
  int bind();
  // Starts serving (returns at once).
  void start();
  // Graceful shutdown (any thread, once): new requests get 503, the listener and idle
  // connections close, in-flight requests finish until `--grace` seconds have passed (then
  // their connections are closed), queued renders still waiting then are answered 503, and
  // the workers destroy their contexts.
  void stop();
  // The start of a rolling update's drain (any thread): /api/v1/health/ready answers 503 so
  // balancers stop sending, while every request is still served as before. stop() follows.
  void beginDrain();
  // The name in X-Atelier-Instance: --instance, else the host name.
  const std::string& instance() const { return instance_; }

  // http::Application
  std::optional<http::Response> admit(http::Request& request) override;
  void handle(http::Request& request, http::Responder respond) override;
  void completed(const http::Request& request, const http::Response& response, std::size_t bytes,
                 double ms) override;

  const ServerOptions& options() const { return options_; }
  const http::Router& router() const { return router_; }

 private:
  ServerOptions options_;
  std::unique_ptr<Metrics> metrics_;
  std::unique_ptr<engine::ImporterPool> importers_;  // null: imports in this process
  std::unique_ptr<ModelStore> models_;
  std::unique_ptr<EnvironmentStore> environments_;  // the pbr style's files, from the models
  std::unique_ptr<engine::RenderService> renderer_;
  std::unique_ptr<DeadlineTimer> timer_;
  std::unique_ptr<RenderHandler> renders_;
  std::unique_ptr<TurntableHandler> turntables_;
  std::unique_ptr<ApiContext> context_;
  // Threads for the part of a render that waits for an import (render routes run on the I/O
  // threads otherwise: a cached image never waits behind imports).
  struct ImportWaits;
  std::unique_ptr<ImportWaits> importWaits_;
  http::Router router_;
  std::unique_ptr<http::HttpServer> http_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> draining_{false};
  std::string instance_;
  std::atomic<bool> stopped_{false};
  std::chrono::steady_clock::time_point started_;
};

}  // namespace atelier::server
