#pragma once
// What the API's route handlers share; each routes file adds its routes with it.
#include <atomic>
#include <chrono>

#include "http/router.hpp"
#include "server_options.hpp"

namespace atelier::server {

class ModelStore;
class RenderService;
class Metrics;
class RenderHandler;
class TurntableHandler;
class ImporterPool;

struct ApiContext {
  const ServerOptions& options;
  ModelStore& models;
  RenderService& renderer;
  Metrics& metrics;
  RenderHandler& renders;
  TurntableHandler& turntables;
  const ImporterPool* importers;  // null: imports in this process
  const std::atomic<bool>& stopping;
  std::chrono::steady_clock::time_point started;
};

// /api/v1/health, /api/v1/styles, /api/v1/openapi.json, /metrics and the web client's files.
void addInfoRoutes(http::Router& router, ApiContext& api);
// GET /api/v1/models, GET /api/v1/models/{id}, POST /api/v1/models (uploads).
void addModelRoutes(http::Router& router, ApiContext& api);
// GET and POST /api/v1/render and /api/v1/sheet.
void addRenderRoutes(http::Router& router, ApiContext& api);

}  // namespace atelier::server
