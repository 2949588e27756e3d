// GET and POST /api/v1/render, /api/v1/sheet (RenderHandler) and /api/v1/turntable
// (TurntableHandler).
#include "api_context.hpp"
#include "render_handler.hpp"
#include "turntable_handler.hpp"

namespace atelier::server {

void addRenderRoutes(http::Router& router, ApiContext& api) {
  // Renders, sheets and turntables never block (their handlers wait for imports on threads of
  // their own): on the I/O threads, a cached image is answered however many handler threads
  // imports hold.
  const http::RouteOptions render{.bodyLimit = api.options.maxBodyKb << 10, .runInline = true};
  for (const bool sheet : {false, true}) {
    const auto handler = [&api, sheet](http::Request& req, const http::Responder& respond) {
      api.renders.handle(req, respond, sheet);
    };
    const std::string path = sheet ? "/api/v1/sheet" : "/api/v1/render";
    router.add("GET", path, handler, render);
    router.add("POST", path, handler, render);
  }
  const auto turntable = [&api](http::Request& req, const http::Responder& respond) {
    api.turntables.handle(req, respond);
  };
  router.add("GET", "/api/v1/turntable", turntable, render);
  router.add("POST", "/api/v1/turntable", turntable, render);
}

}  // namespace atelier::server
