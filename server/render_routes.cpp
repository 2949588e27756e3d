// GET and POST /api/v1/render and /api/v1/sheet (RenderHandler does the work).
#include "api_context.hpp"
#include "render_handler.hpp"
#include "turntable_handler.hpp"

namespace atelier::server {

void addRenderRoutes(http::Router& router, ApiContext& api) {
  const http::RouteOptions json{.bodyLimit = api.options.maxBodyKb << 10, .runInline = false};
  for (const bool sheet : {false, true}) {
    const auto handler = [&api, sheet](http::Request& req, http::Responder respond) {
      api.renders.handle(req, std::move(respond), sheet);
    };
    const std::string path = sheet ? "/api/v1/sheet" : "/api/v1/render";
    router.add("GET", path, handler, json);
    router.add("POST", path, handler, json);
  }
  const auto turntable = [&api](http::Request& req, http::Responder respond) {
    api.turntables.handle(req, std::move(respond));
  };
  router.add("GET", "/api/v1/turntable", turntable, json);
  router.add("POST", "/api/v1/turntable", turntable, json);
}

}  // namespace atelier::server
