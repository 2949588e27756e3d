// Health, the style schema, the OpenAPI document, metrics and the web client: cheap, never
// blocking, so they run on the I/O threads and answer while every handler thread is busy.
#include "api_context.hpp"
#include "atelier/api/metrics.hpp"
#include "atelier/core/resident_memory.hpp"
#include "atelier/core/styles.hpp"
#include "atelier/core/version.hpp"
#include "atelier/importers/importer_pool.hpp"
#include "atelier/service/render_service.hpp"
#include "json_response.hpp"
#include "model_store.hpp"
#include "web_files.hpp"

namespace atelier::server {

namespace {

const char* contentTypeOf(const std::string& name) {
  const std::string ext = name.substr(name.rfind('.') + 1);
  return ext == "html"  ? "text/html; charset=utf-8"
         : ext == "js"  ? "text/javascript"
         : ext == "css" ? "text/css"
         : ext == "svg" ? "image/svg+xml"
                        : "application/octet-stream";
}

http::Response text(std::string body, const char* type) {
  http::Response r;
  r.contentType = type;
  r.body = std::move(body);
  return r;
}

// How models are imported: in sandboxed processes (and which confinement this kernel gives
// them) or in the server's own.
nlohmann::json importsJson(const engine::ImporterPool* importers) {
  if (!importers) return {{"isolated", false}};
  const engine::SandboxReport s = importers->sandbox();
  return {
      {"isolated", true}, {"landlock", s.landlock},          {"seccomp", s.seccomp},
      {"notes", s.notes}, {"crashes", importers->crashes()}, {"timeouts", importers->timeouts()}};
}

// The frame memory budget in MiB: what it allows, holds now and held at most.
nlohmann::json frameMemoryJson(const engine::FrameMemory& m) {
  const auto mib = [](std::size_t bytes) { return static_cast<double>(bytes) / (1 << 20); };
  return {{"budget_mb", mib(m.budget)}, {"used_mb", mib(m.used)}, {"peak_mb", mib(m.peak)}};
}

// What a request may ask for, as this server enforces it (clients show these, not their own).
nlohmann::json limitsJson(const ServerOptions& o) {
  return {{"max_side", o.maxSide},       {"max_pixels", o.maxPixels},
          {"max_samples", o.maxSamples}, {"max_turntable_pixels", o.maxTurntablePixels},
          {"uploads", o.allowUpload},    {"max_upload_mb", o.maxUploadMb}};
}

}  // namespace

std::string notReadyReason(const ApiContext& api) {
  const engine::RenderService& r = api.renderer;
  if (api.stopping) return "shutting_down";
  if (api.draining) return "draining";
  if (api.options.requireGpu && r.glInfo().software) return "no_gpu";
  if (r.warmupFailures() > 0) return "warmup_failed";
  if (r.warmWorkers() < r.workers()) return "warming_up";
  // Not a full queue: that is a 429 for the request, and a burst would take every instance out
  // of the balancer at once, cache hits and all (readiness flapped within 0.23 s of one).
  return "";
}

void addInfoRoutes(http::Router& router, ApiContext& api) {
  const http::RouteOptions cheap{.bodyLimit = 0, .runInline = true};
  // Liveness: the process answers (a balancer's or kubelet's restart decision). Never blocks.
  router.add(
      "GET", "/api/v1/health/live",
      [&api](http::Request&, const http::Responder& respond) {
        respond(jsonResponse({{"status", "live"}, {"instance", api.instance}}));
      },
      cheap);
  // Readiness: whether to send this server traffic now; 503 names the reason.
  router.add(
      "GET", "/api/v1/health/ready",
      [&api](http::Request&, const http::Responder& respond) {
        const std::string reason = notReadyReason(api);
        nlohmann::json body = {{"ready", reason.empty()}, {"instance", api.instance}};
        if (!reason.empty()) body["reason"] = reason;
        http::Response r = jsonResponse(body, reason.empty() ? 200 : 503);
        r.set("Cache-Control", "no-store");
        respond(std::move(r));
      },
      cheap);
  router.add(
      "GET", "/api/v1/health",
      [&api](http::Request&, const http::Responder& respond) {
        const engine::RenderService& r = api.renderer;
        const GlInfo& gl = r.glInfo();
        const int failures = r.warmupFailures();
        const std::string reason = notReadyReason(api);
        const char* status = api.stopping   ? "shutting_down"
                             : api.draining ? "draining"
                             : failures > 0 ? "degraded"
                                            : "ok";
        respond(jsonResponse({{"status", status},
                              {"ready", reason.empty()},
                              {"not_ready_reason", reason},
                              {"instance", api.instance},
                              {"gl",
                               {{"vendor", gl.vendor},
                                {"renderer", gl.renderer},
                                {"version", gl.version},
                                {"platform", gl.platform}}},
                              {"workers", r.workers()},
                              {"warm_workers", r.warmWorkers()},
                              {"warmup_failures", failures},
                              {"context_restarts", r.contextRestarts()},
                              {"queue_depth", r.queueDepth()},
                              {"queue_capacity", r.capacity()},
                              {"models_loaded", api.models.loaded()},
                              {"limits", limitsJson(api.options)},
                              {"render_memory", frameMemoryJson(r.frameMemory())},
                              {"rss_mb", static_cast<double>(residentBytes()) / (1 << 20)},
                              {"imports", importsJson(api.importers)},
                              {"uptime_s", std::chrono::duration<double>(
                                               std::chrono::steady_clock::now() - api.started)
                                               .count()}},
                             api.stopping ? 503 : 200));
      },
      cheap);
  router.add(
      "GET", "/api/v1/styles",
      [](http::Request&, const http::Responder& respond) {
        respond(text(styleSchemaJson(), "application/json"));
      },
      cheap);
  router.add(
      "GET", "/api/v1/openapi.json",
      [](http::Request&, const http::Responder& respond) {
        respond(text(std::string(web::find("openapi.json")), "application/json"));
      },
      cheap);
  router.add(
      "GET", "/metrics",
      [&api](http::Request&, const http::Responder& respond) {
        // Which build, on which GL, each instance runs: join it to any other series by instance.
        const GlInfo& gl = api.renderer.glInfo();
        const std::string buildInfo =
            "# HELP atelier_build_info The version and the GL renderer this instance draws "
            "with.\n# TYPE atelier_build_info gauge\natelier_build_info{version=\"" +
            Metrics::escapeLabel(kVersion) + "\",gl_renderer=\"" +
            Metrics::escapeLabel(gl.renderer) + "\",gl_vendor=\"" +
            Metrics::escapeLabel(gl.vendor) + "\"} 1\n";
        respond(text(api.metrics.render() + buildInfo, "text/plain; version=0.0.4"));
      },
      cheap);
  // The web client (web/, embedded at build time).
  const auto file = [](http::Request& req, const http::Responder& respond) {
    const std::string name = req.pathParams.empty() ? "index.html" : req.pathParams[0];
    const bool plain =
        name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-.") == std::string::npos;
    const std::string_view body = plain ? web::find(name) : std::string_view();
    if (body.empty() || name == "openapi.json")
      return respond(errorResponseFor(Error(ErrorCode::kNotFound, "no file /" + name, "path")));
    http::Response r = text(std::string(body), contentTypeOf(name));
    r.set("Cache-Control", "no-cache");
    respond(std::move(r));
  };
  router.add("GET", "/", file, cheap);
  router.add("GET", "/{file}", file, cheap);
}

}  // namespace atelier::server
