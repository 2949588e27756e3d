#include "atelier/api/api_server.hpp"

#include <unistd.h>

#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>

#include <cstdio>
#include <ctime>

#include <nlohmann/json.hpp>

#include "api_context.hpp"
#include "atelier/api/metrics.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/log_event.hpp"
#include "atelier/core/resident_memory.hpp"
#include "atelier/core/sha256.hpp"
#include "atelier/core/utc_time.hpp"
#include "atelier/http/error_response.hpp"
#include "atelier/http/http_error.hpp"
#include "atelier/http/http_server.hpp"
#include "atelier/import/scene_import.hpp"
#include "atelier/importers/importer_pool.hpp"
#include "atelier/media/environment_decode.hpp"
#include "deadline_timer.hpp"
#include "environment_store.hpp"
#include "json_response.hpp"
#include "model_store.hpp"
#include "render_handler.hpp"
#include "turntable_handler.hpp"

namespace atelier::server {

using nlohmann::json;

namespace {

// Decoded environments are at most 1024 x 512 linear RGB floats (6 MiB): five are kept.
constexpr std::size_t kEnvironmentCacheBytes = std::size_t{30} << 20;

// --instance, else the host name (a pod's name in Kubernetes), else "atelier".
std::string instanceName(const ServerOptions& o) {
  if (!o.instance.empty()) return o.instance;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) == 0 && host[0] != '\0') return host;
  return "atelier";
}

// Whether an Authorization header carries the token: the scheme is case-insensitive (RFC 9110
// section 11.1), and the credentials are compared through their SHA-256 digests, every byte,
// so the time taken says nothing of how much of a guess was right.
bool authorized(const std::optional<std::string>& header, const std::string& token) {
  if (!header || header->size() < 7 || http::lowerAscii(header->substr(0, 7)) != "bearer ")
    return false;
  std::size_t at = 7;
  while (at < header->size() && (*header)[at] == ' ') ++at;
  const std::string a = sha256Hex(header->substr(at)), b = sha256Hex(token);
  unsigned char differ = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    differ |= static_cast<unsigned char>(a[i] ^ b[i]);
  return differ == 0 && a.size() == b.size();
}

// What answers without the token: the probes' GET and HEAD of liveness and readiness (kubelet,
// HAProxy's check and the image's HEALTHCHECK send none, and they tell nothing but "up" and
// "ready"), and /metrics when --metrics-without-token says so.
bool openWithoutToken(const http::Request& req, const ServerOptions& o) {
  if (req.method != "GET" && req.method != "HEAD") return false;
  return req.path == "/api/v1/health/live" || req.path == "/api/v1/health/ready" ||
         (o.metricsWithoutToken && req.path == "/metrics");
}

http::ServerLimits limitsFrom(const ServerOptions& o, const std::string& instance) {
  http::ServerLimits l;
  l.maxConnections = o.maxConnections;
  l.maxHeaders = o.maxHeaders;
  l.maxHeadBytes = o.maxHeadKb << 10;
  l.headTimeout = std::chrono::milliseconds(o.headTimeoutMs);
  l.bodyTimeout = std::chrono::milliseconds(o.bodyTimeoutMs);
  l.keepAlive = std::chrono::seconds(o.keepAliveSeconds);
  l.handlerThreads = o.threads;
  l.maxBodyMemory = o.maxBodyMemoryMb << 20;
  l.maxResponseMemory = o.maxResponseMemoryMb << 20;
  l.writeStall = std::chrono::milliseconds(o.writeStallMs);
  l.responseHeaders = {{"X-Atelier-Instance", instance}};
  l.trustedProxies = http::TrustedProxies(o.trustedProxies);
  l.forwardedHeader = o.forwardedHeader == "forwarded" ? http::ForwardedHeader::kForwarded
                                                       : http::ForwardedHeader::kXForwardedFor;
  return l;
}

}  // namespace

struct ApiServer::ImportWaits {
  explicit ImportWaits(std::size_t threads) : pool(threads) {}
  boost::asio::thread_pool pool;
};

ApiServer::ApiServer(ServerOptions options, std::unique_ptr<engine::RenderService> renderer)
    : options_(std::move(options)),
      metrics_(std::make_unique<Metrics>()),
      renderer_(std::move(renderer)),
      started_(std::chrono::steady_clock::now()) {
  instance_ = instanceName(options_);
  ImportOptions import;
  import.maxTriangles = options_.maxTriangles;
  import.maxTextureSide = options_.maxTextureSide;
  import.maxTexturePixels = options_.maxTexturePixels;
  if (options_.isolateImports) {
    importers_ = std::make_unique<engine::ImporterPool>(
        engine::ImporterOptions::forTimeout(options_.importWorkers, options_.importTimeoutMs));
  }
  models_ = std::make_unique<ModelStore>(
      options_.models,
      options_.allowUpload ? options_.dataDir / "uploads" : std::filesystem::path(),
      options_.cacheMb << 20, import, importers_.get());
  if (!renderer_) throw Error(ErrorCode::kInternal, "ApiServer needs a render service");
  timer_ = std::make_unique<DeadlineTimer>();
  importWaits_ = std::make_unique<ImportWaits>(static_cast<std::size_t>(options_.threads));
  const Offload offload = [pool = &importWaits_->pool](std::function<void()> work) {
    boost::asio::post(*pool, std::move(work));
  };
  environments_ = std::make_unique<EnvironmentStore>(options_.models, kMaxEnvironmentFileBytes,
                                                     kEnvironmentCacheBytes);
  renders_ = std::make_unique<RenderHandler>(options_, *models_, *environments_, *renderer_,
                                             *metrics_, *timer_, offload);
  turntables_ = std::make_unique<TurntableHandler>(options_, *models_, *environments_, *renderer_,
                                                   *timer_, offload);
  context_ = std::make_unique<ApiContext>(ApiContext{options_, *models_, *renderer_, *metrics_,
                                                     *renders_, *turntables_, importers_.get(),
                                                     stopping_, draining_, started_, instance_});
  metrics_->addGauge("atelier_queue_depth", "Jobs waiting for a render worker.",
                     [this] { return static_cast<double>(renderer_->queueDepth()); });
  metrics_->addGauge("atelier_models_loaded", "Imported models in the model cache.",
                     [this] { return static_cast<double>(models_->loaded()); });
  metrics_->addGauge("atelier_environment_cache_bytes",
                     "Bytes of decoded environment images (environment=) kept.",
                     [this] { return static_cast<double>(environments_->cachedBytes()); });
  metrics_->addGauge("atelier_response_cache_bytes", "Bytes of PNG in the response cache.",
                     [this] { return static_cast<double>(renders_->cacheBytes()); });
  metrics_->addGauge("atelier_render_memory_bytes",
                     "Frame memory the render workers hold (of --render-memory-mb).",
                     [this] { return static_cast<double>(renderer_->frameMemory().used); });
  metrics_->addGauge("atelier_render_workers", "Render workers (GL contexts).",
                     [this] { return static_cast<double>(renderer_->workers()); });
  metrics_->addGauge("atelier_render_workers_busy", "Render workers drawing a job now.",
                     [this] { return static_cast<double>(renderer_->busyWorkers()); });
  metrics_->addGauge("atelier_renders_in_flight", "Renders queued or being drawn.", [this] {
    return static_cast<double>(renderer_->queueDepth()) + renderer_->busyWorkers();
  });
  metrics_->addCounter("atelier_context_restarts_total",
                       "GL contexts a worker restarted (llvmpipe memory past --recycle-rss-mb).",
                       [this] { return static_cast<double>(renderer_->contextRestarts()); });
  if (importers_) {
    metrics_->addCounter("atelier_import_crashes_total", "Imports whose sandboxed importer died.",
                         [this] { return static_cast<double>(importers_->crashes()); });
    metrics_->addCounter("atelier_import_timeouts_total", "Imports killed at --import-timeout.",
                         [this] { return static_cast<double>(importers_->timeouts()); });
  }
  models_->setObserver([m = metrics_.get()](bool hit) { m->countModelCache(hit); },
                       [m = metrics_.get()](double seconds) { m->observeImport(seconds); });
  // Readiness as a series: 1 when ready, and which reason holds when not (an alert names it).
  metrics_->addGauge("atelier_ready", "1 when /api/v1/health/ready answers 200, else 0.",
                     [this] { return notReadyReason(*context_).empty() ? 1.0 : 0.0; });
  metrics_->addLabelledGauge(
      "atelier_not_ready", "1 for the reason readiness fails now, 0 for the others.", "reason",
      [this] {
        const std::string now = notReadyReason(*context_);
        Metrics::LabelledValues out;
        for (const char* reason :
             {"shutting_down", "draining", "no_gpu", "warmup_failed", "warming_up"})
          out.emplace_back(reason, now == reason ? 1.0 : 0.0);
        return out;
      });
  metrics_->addGauge("atelier_http_open_connections", "Open client connections.",
                     [this] { return http_ ? static_cast<double>(http_->openConnections()) : 0; });
  addInfoRoutes(router_, *context_);
  addModelRoutes(router_, *context_);
  addRenderRoutes(router_, *context_);
  http_ = std::make_unique<http::HttpServer>(*this, limitsFrom(options_, instance_));
}

ApiServer::~ApiServer() {
  stop();
}

int ApiServer::bind() {
  return http_->bind(options_.host, options_.port);
}

void ApiServer::start() {
  http_->start();
}

void ApiServer::beginDrain() {
  draining_ = true;
}

void ApiServer::stop() {
  if (stopped_.exchange(true)) return;
  stopping_ = true;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(options_.graceSeconds);
  const std::size_t forced = http_->drain(deadline);
  if (forced > 0)
    logEvent("warning", "connections_closed",
             std::to_string(forced) + " connection(s) still open after the " +
                 std::to_string(options_.graceSeconds) + " s grace, closed",
             {{"connections", forced}});
  if (importers_) importers_->killAll();  // an import still running now fails at once
  renderer_->shutdown(deadline);          // queued renders not started by then are answered 503
  importWaits_->pool.join();              // renders that waited for an import are answered
  http_->stop();
  timer_.reset();  // before the handler its callbacks use
}

std::optional<http::Response> ApiServer::admit(http::Request& req) {
  if (stopping_) {
    http::Response r = http::errorResponse(503, "shutting_down", "the server is shutting down");
    r.close = true;
    return r;
  }
  if (!options_.token.empty() && !openWithoutToken(req, options_) &&
      !authorized(req.header("authorization"), options_.token)) {
    http::Response r = http::errorResponse(
        401, "unauthorized", "a valid 'Authorization: Bearer <token>' header is required");
    r.set("WWW-Authenticate", "Bearer");
    return r;
  }
  if (req.method == "HEAD") {  // every GET route answers HEAD (RFC 9110 section 9.3.2)
    req.method = "GET";
    req.headOnly = true;
  }
  const http::Router::Match m = router_.match(req.method, req.path);
  if (!m.route) {
    if (m.allowed.empty())
      return http::errorResponse(404, "not_found", "no route " + req.method + " " + req.path,
                                 "path");
    std::string allow;
    for (const std::string& method : m.allowed)
      allow += (allow.empty() ? "" : ", ") + method + (method == "GET" ? ", HEAD" : "");
    http::Response r = http::errorResponse(
        405, "method_not_allowed", req.method + " is not allowed here (allowed: " + allow + ")");
    r.set("Allow", allow);
    return r;
  }
  req.route = m.route->pattern;
  req.routeIndex = m.index;
  req.pathParams = m.params;
  req.bodyLimit = m.route->options.bodyLimit;
  req.runInline = m.route->options.runInline;
  return std::nullopt;
}

void ApiServer::handle(http::Request& req, http::Responder respond) {
  try {
    // The route admit() matched.
    const auto& routes = router_.routes();
    if (req.routeIndex < 0 || req.routeIndex >= static_cast<int>(routes.size()))
      return respond(http::errorResponse(404, "not_found", "no route", "path"));
    routes[static_cast<std::size_t>(req.routeIndex)].handler(req, respond);
  } catch (...) {
    respond(responseForCurrentException(req.method + " " + req.route));
  }
}

namespace {

// Liveness and readiness: polled every few seconds by each kubelet and balancer, they would
// drown the log (--log-probes keeps them).
bool isProbe(const http::Request& req) {
  return req.path == "/api/v1/health/live" || req.path == "/api/v1/health/ready";
}

// Server-Timing's "queue;dur=1.50, render;dur=20.1, ..." as {"queue_ms": 1.5, ...}.
void addTimings(json& line, const std::string& timing) {
  for (std::size_t start = 0; start < timing.size();) {
    const std::size_t comma = std::min(timing.find(',', start), timing.size());
    const std::string item = timing.substr(start, comma - start);
    const std::size_t semi = item.find(";dur=");
    if (semi != std::string::npos) {
      const std::string name =
          item.substr(item.find_first_not_of(' '), semi - item.find_first_not_of(' '));
      try {
        line[name + "_ms"] = std::stod(item.substr(semi + 5));
      } catch (const std::exception&) {  // our own header: never, but a log must not throw
      }
    }
    start = comma + 1;
  }
}

}  // namespace

void ApiServer::completed(const http::Request& req, const http::Response& res, std::size_t bytes,
                          double ms) {
  metrics_->countRequest(req.route, res.status, ms / 1000.0);
  if (options_.quiet || (isProbe(req) && !options_.logProbes)) return;
  const auto header = [&](const char* name) { return res.header(name).value_or(""); };
  json line = {{"ts", utcNowIso(true)},
               {"method", req.headOnly ? std::string("HEAD") : req.method},
               {"path", req.path.empty() ? req.target : req.path},
               {"route", req.route},
               {"status", res.status},
               {"bytes", bytes},
               {"ms", ms},
               {"client", req.peer},
               {"instance", instance_},
               {"request_id", req.requestId}};
  // A render's: its model (from the query, which POSTs may carry too), style, cache outcome
  // and, when it was made now, where its time went.
  if (auto model = req.param("model"); model && model->size() <= 1024) line["model"] = *model;
  if (auto style = res.header("X-Atelier-Style")) line["style"] = *style;
  if (auto cache = res.header("X-Atelier-Cache")) {
    line["cache"] = *cache;
    if (*cache == "miss") addTimings(line, header("Server-Timing"));
  }
  // W3C trace context, as sent (a tracer joins the line to its span); bounded like every field.
  if (auto trace = req.header("traceparent"); trace && trace->size() <= 128)
    line["traceparent"] = *trace;
  // Every string came from a client: ill-formed bytes become U+FFFD, never an exception.
  logLine(line);
}

}  // namespace atelier::server
