#pragma once
// What the API's route handlers share; each routes file adds its routes with it.
#include <atomic>
#include <chrono>
#include <string>

#include "atelier/api/server_options.hpp"
#include "atelier/http/router.hpp"

namespace atelier::engine {
class RenderService;
class ImporterPool;
}  // namespace atelier::engine

namespace atelier::server {

class ModelStore;
class Metrics;
class RenderHandler;
class TurntableHandler;

struct ApiContext {
  const ServerOptions& options;
  ModelStore& models;
  engine::RenderService& renderer;
  Metrics& metrics;
  RenderHandler& renders;
  TurntableHandler& turntables;
  const engine::ImporterPool* importers;  // null: imports in this process
  const std::atomic<bool>& stopping;
  const std::atomic<bool>& draining;  // SIGTERM's drain delay: not ready, still serving
  std::chrono::steady_clock::time_point started;
  std::string instance;  // this server's name in X-Atelier-Instance
};

// Why this server should get no new traffic now ("shutting_down", "draining",
// "warmup_failed", "warming_up", "queue_full"), or an empty string when it is ready.
std::string notReadyReason(const ApiContext& api);

// /api/v1/health, /api/v1/styles, /api/v1/openapi.json, /metrics and the web client's files.
void addInfoRoutes(http::Router& router, ApiContext& api);
// GET /api/v1/models, GET /api/v1/models/{id}, POST /api/v1/models (uploads).
void addModelRoutes(http::Router& router, ApiContext& api);
// GET and POST /api/v1/render and /api/v1/sheet.
void addRenderRoutes(http::Router& router, ApiContext& api);

}  // namespace atelier::server
