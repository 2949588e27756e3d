#include "render_handler.hpp"

#include "atelier/core/clock.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string_view>

#include "atelier/api/metrics.hpp"
#include "atelier/core/sha256.hpp"
#include "atelier/http/error_response.hpp"
#include "atelier/http/negotiation.hpp"
#include "atelier/service/render_service.hpp"
#include "deadline_timer.hpp"
#include "job_request.hpp"
#include "json_response.hpp"
#include "model_store.hpp"

namespace atelier::server {

namespace {

// The client's stream (X-Atelier-Stream: up to 64 of [A-Za-z0-9_-]) keyed by its address, or
// "" when none is named. Anything else in the header is a 400 naming it.
std::string streamKey(const http::Request& req) {
  const auto name = req.header("x-atelier-stream");
  if (!name || name->empty()) return "";
  if (name->size() > 64 ||
      name->find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
          std::string::npos)
    throw Error(ErrorCode::kInvalidArgument,
                "X-Atelier-Stream must be 1-64 letters, digits, '_' or '-'",
                "header.x-atelier-stream");
  return req.peer + "|" + *name;
}

using Clock = std::chrono::steady_clock;

std::string timingHeader(const engine::RenderOutcome& o, double importMs) {
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "queue;dur=%.2f, import;dur=%.2f, render;dur=%.2f, readback;dur=%.2f, encode;dur=%.2f",
      o.queueMs, importMs, o.renderMs, o.readbackMs, o.encodeMs);
  return buf;
}

// The headers every answer of this route carries, image or error (the log reads them).
void annotate(http::Response& r, const std::string& style, const char* cache,
              Clock::time_point start) {
  r.set("X-Atelier-Style", style);
  if (cache) r.set("X-Atelier-Cache", cache);
  r.set("X-Atelier-Ms", std::to_string(msSince(start)));
}

// Whether an Accept header names image/webp with a quality above 0 ("*/*" does not: PNG stays
// the default for clients that did not say).
http::Response image(const CachedResponse& c, const std::string& serverTiming,
                     const std::string& cacheControl) {
  http::Response r;
  r.contentType = c.contentType;
  r.sharedBody = c.bytes;   // slow readers of one image share one copy
  r.set("Vary", "Accept");  // without format=, the Accept header picks WebP or PNG
  r.set("ETag", c.etag);
  r.set("Cache-Control", cacheControl);
  r.set("Server-Timing", serverTiming);
  r.set("Accept-Ranges", "none");  // generated images are sent whole: no multipart bombs
  // Fewer than asked when the driver or the frame memory budget allowed no more.
  r.set("X-Atelier-Samples", std::to_string(c.samples));
  return r;
}

// Who answers first, the render or the deadline, answers alone.
struct Race {
  http::Responder respond;
  std::atomic<bool> answered{false};
  bool claim() { return !answered.exchange(true); }
};

}  // namespace

std::string imageCacheControl(int maxAgeSeconds) {
  return maxAgeSeconds > 0 ? "public, max-age=" + std::to_string(maxAgeSeconds) : "no-cache";
}

std::string responseKey(const nlohmann::json& canonical, const std::string& modelContent,
                        const std::optional<EnvironmentRef>& environment) {
  std::string text = canonical.dump() + "\n" + modelContent;
  if (environment) text += "\n" + environment->version;
  return sha256Hex(text);
}

RenderHandler::RenderHandler(const ServerOptions& options, ModelStore& models,
                             EnvironmentStore& environments, engine::RenderService& renderer,
                             Metrics& metrics, DeadlineTimer& timer, Offload offload)
    : options_(options),
      models_(models),
      environments_(environments),
      renderer_(renderer),
      metrics_(metrics),
      timer_(timer),
      responses_(options.responseCacheMb << 20),
      produced_(8 << 20),
      offload_(std::move(offload)) {}

RenderHandler::~RenderHandler() = default;

std::size_t RenderHandler::cacheBytes() const {
  return responses_.bytes();
}

// A render that missed the cache: all it needs once the request itself may be gone (an
// early 504 lets the connection read its next request).
struct RenderHandler::Pending {
  std::shared_ptr<Race> race;
  std::function<void(http::Response)> fail;
  engine::RenderTask task;  // without its scene
  ModelRef model;
  std::optional<EnvironmentRef> environment;     // to be decoded before the render, if named
  std::optional<EnvironmentRef> environmentRef;  // named by the job: part of the key
  nlohmann::json canonical;                      // the job, its output and sheet: the key
  std::optional<std::string> ifNoneMatch;
  std::string key, etag;  // empty until the model's content key is known
  std::string style, logStyle, stream;
  Clock::time_point start;
};

void RenderHandler::handle(const http::Request& req, const http::Responder& respond, bool sheet) {
  // The deadline counts from the request's arrival: time spent waiting for a thread counts.
  const auto start = req.received == Clock::time_point() ? Clock::now() : req.received;
  const RenderRequest parsed = parseRenderRequest(req, sheet);
  checkServerLimits(parsed, options_);
  EncodeOptions encoding = parsed.encoding;
  // Without format=, the client's Accept chooses: PNG on ties and by default, WebP (lossless:
  // the same pixels, smaller) or JPEG when the client ranks them higher.
  if (!parsed.formatNamed && !parsed.pass) {  // a pass is always PNG
    const std::string type =
        http::negotiateMediaType(req.header("accept"), {"image/png", "image/webp", "image/jpeg"});
    if (type == "image/webp") encoding.format = ImageFormat::kWebp;
    if (type == "image/jpeg") encoding.format = ImageFormat::kJpeg;
  }
  nlohmann::json canonical = parsed.canonical;
  canonical["output"] = {{"format", formatName(encoding.format)}, {"quality", encoding.quality}};
  const ModelRef model = models_.resolve(parsed.job.model);
  std::optional<EnvironmentRef> environment;
  if (!parsed.job.environment.name.empty())
    environment = environments_.resolve(parsed.job.environment.name);
  if (sheet)
    canonical["sheet"] = {{"styles", parsed.sheetStyles}, {"columns", parsed.sheetColumns}};
  // A technique name, never a client's string: metric labels stay a fixed set.
  const std::string style = sheet ? std::string("sheet") : canonical["style"].get<std::string>();
  const std::string logStyle = sheet ? std::string("sheet") : parsed.job.style;

  auto p = std::make_shared<Pending>();
  p->race = std::make_shared<Race>();
  p->race->respond = respond;
  p->fail = [race = p->race, logStyle, start](http::Response r) {
    annotate(r, logStyle, nullptr, start);
    race->respond(std::move(r));
  };
  p->model = model;
  p->canonical = std::move(canonical);
  p->ifNoneMatch = req.header("if-none-match");
  p->style = style;
  p->logStyle = logStyle;
  p->start = start;
  p->task.job = parsed.job;
  p->task.sheetStyles = parsed.sheetStyles;
  p->task.sheetColumns = parsed.sheetColumns;
  p->task.encoding = encoding;
  p->task.deadline = start + std::chrono::milliseconds(options_.timeoutMs);
  p->task.clientGone = req.clientGone;
  p->task.client = req.peer;
  p->stream = streamKey(req);
  p->environmentRef = environment;

  // The key needs the model's content: known without reading a byte when its files are as
  // they were at its last import (a stat each), else known after the import.
  if (const auto content = models_.contentKey(model)) {
    keyResponse(*p, *content);
    if (answerFromCache(*p)) return;
  }
  // The deadline covers the import too: the 504 goes out on time while a slow import runs on
  // (up to --import-timeout; its scene is kept for the next request).
  timer_.at(p->task.deadline, [race = p->race, fail = p->fail, this] {
    if (!race->claim()) return;
    fail(http::errorResponse(504, "timeout",
                             "the request did not finish within " +
                                 std::to_string(options_.timeoutMs) + " ms (--timeout-ms)"));
  });
  if (environment) {
    if (auto env = environments_.loaded(*environment))
      p->task.job.environment = *env;
    else
      p->environment = environment;
  }
  if (!p->environment && !p->key.empty())
    if (auto scene = models_.lookUp(model)) return submit(p, std::move(scene), 0);
  // The model is to be imported or the environment decoded: waited for on a thread that may
  // block, never this one.
  const auto waitForImport = [this, p] {
    try {
      if (p->environment) p->task.job.environment = environments_.load(*p->environment);
      double importMs = 0;
      auto scene = models_.scene(p->model, &importMs, p->task.deadline);
      if (p->race->answered) return;  // the deadline passed during the import: nobody waits
      if (p->key.empty()) {           // now the content is known: the image may be made already
        keyResponse(*p, scene->contentKey);
        if (answerFromCache(*p)) return;
      }
      submit(p, std::move(scene), importMs);
    } catch (...) {
      if (p->race->claim()) p->fail(responseForCurrentException("render"));
    }
  };
  if (offload_)
    offload_(waitForImport);
  else
    waitForImport();
}

void RenderHandler::keyResponse(Pending& p, const std::string& modelContent) const {
  p.key = responseKey(p.canonical, modelContent, p.environmentRef);
  p.etag = "\"" + p.key.substr(0, 32) + "\"";
}

bool RenderHandler::answerFromCache(Pending& p) {
  if (http::ifNoneMatch(p.ifNoneMatch, p.etag) && produced_.get(p.key)) {
    if (!p.race->claim()) return true;
    http::Response r;
    r.status = 304;
    r.set("ETag", p.etag);
    r.set("Cache-Control", imageCacheControl(options_.cacheMaxAge));
    r.set("Vary", "Accept");
    annotate(r, p.logStyle, "revalidated", p.start);
    p.race->respond(std::move(r));
    return true;
  }
  if (auto cached = responses_.get(p.key)) {
    if (!p.race->claim()) return true;
    metrics_.countCache(true);
    http::Response r = image(**cached, (*cached)->serverTiming + ", cache;desc=hit",
                             imageCacheControl(options_.cacheMaxAge));
    annotate(r, p.logStyle, "hit", p.start);
    p.race->respond(std::move(r));
    return true;
  }
  metrics_.countCache(false);
  return false;
}

void RenderHandler::submit(const std::shared_ptr<Pending>& p, std::shared_ptr<const Scene> scene,
                           double importMs) {
  engine::RenderTask task = p->task;
  task.scene = std::move(scene);
  // A named stream: this request supersedes the stream's previous one (dropped if queued).
  RenderStreams::Flag superseded;
  if (!p->stream.empty()) task.superseded = superseded = streams_.next(p->stream);
  const auto race = p->race;
  const auto fail = p->fail;
  const bool queued = renderer_.submit(std::move(task), [this, p, race, fail, importMs,
                                                         superseded](engine::RenderOutcome out) {
    if (!p->stream.empty()) streams_.done(p->stream, superseded);
    metrics_.observeQueueWait(out.queueMs / 1000.0);  // every job taken from the queue, or not
    if (out.superseded)
      metrics_.countDropped("superseded");
    else if (out.abandoned)
      metrics_.countDropped("client_gone");
    if (out.error && out.error->code() == ErrorCode::kTimeout) metrics_.countDropped("deadline");
    if (out.tooLate) metrics_.countDropped("too_late");
    if (!race->claim()) return;  // the deadline answered already
    if (out.superseded)          // the client asked for a newer view of the same stream
      return fail(http::errorResponse(409, "superseded",
                                      "a newer request of this X-Atelier-Stream replaced it"));
    if (out.abandoned)  // nobody is listening; the log shows what became of it
      return fail(http::errorResponse(499, "client_closed", "the client closed the connection"));
    if (out.shuttingDown)
      return fail(http::errorResponse(503, "shutting_down", "the server is shutting down"));
    if (out.timedOut)
      return fail(
          http::errorResponse(504, "timeout", "the render waited in the queue past the deadline"));
    if (out.tooLate) {  // not started: the server is busy, and the client can come back
      http::Response r = http::errorResponse(
          503, "overloaded",
          "the render would take about " + std::to_string(std::lround(out.expectedMs)) +
              " ms here, more than is left of its deadline after waiting in the queue; retry "
              "shortly");
      r.set("Retry-After", "1");
      return fail(std::move(r));
    }
    if (out.error) return fail(errorResponseFor(*out.error));
    metrics_.observeRender(p->style, (out.renderMs + out.readbackMs) / 1000.0,
                           out.encodeMs / 1000.0);
    auto entry = std::make_shared<CachedResponse>();
    // pass=: the pass's PNG is the answer (the beauty was made beside it).
    const std::vector<std::uint8_t>& body =
        p->task.job.passes && !out.passes.empty() ? out.passes.front().png : out.encoded;
    entry->bytes = std::make_shared<const std::string>(body.begin(), body.end());
    entry->contentType = p->task.job.passes ? "image/png" : mimeType(p->task.encoding.format);
    entry->etag = p->etag;
    entry->serverTiming = timingHeader(out, importMs);
    entry->samples = out.samplesUsed;
    responses_.put(p->key, entry, entry->bytes->size());
    produced_.put(p->key, true, 64);
    http::Response r = image(*entry, entry->serverTiming, imageCacheControl(options_.cacheMaxAge));
    annotate(r, p->logStyle, "miss", p->start);
    race->respond(std::move(r));
  });
  if (!queued) {
    if (!race->claim()) return;
    http::Response r =
        http::errorResponse(429, "queue_full",
                            "the render queue is full (" + std::to_string(renderer_.capacity()) +
                                " jobs); retry shortly");
    r.set("Retry-After", "1");
    return fail(std::move(r));
  }
}

}  // namespace atelier::server
