#include "api_server.hpp"

#include <httplib.h>

#include <cstdio>
#include <ctime>
#include <sstream>
#include <tuple>

#include "atelier/error.hpp"
#include "atelier/job_json.hpp"
#include "atelier/styles.hpp"
#include "lru_cache.hpp"
#include "metrics.hpp"
#include "model_store.hpp"
#include "render_pool.hpp"
#include "sha256.hpp"
#include "web_files.hpp"

namespace atelier::server {

using nlohmann::json;

struct CachedResponse {
  std::string png;
  std::string etag;
  std::string serverTiming;
};

namespace {

// Every style and preset at the web client's sizes: its drag previews (224x168, one sample)
// and its default image (640x480, the default samples). llvmpipe builds shader variants per
// program and state, and a first frame at a size pays for fresh framebuffer memory; the
// renderer keeps the last few targets, so the sizes clients use are the ones worth warming.
std::vector<RenderJob> warmupJobs() {
  const std::vector<std::string> names = styleAndPresetNames();
  std::vector<RenderJob> jobs;
  for (const auto& [width, height, samples] :
       {std::tuple{224, 168, 1}, std::tuple{640, 480, RenderJob{}.samples}})
    for (const std::string& name : names) {
      RenderJob job;
      job.style = name;
      job.width = width;
      job.height = height;
      job.samples = samples;
      jobs.push_back(job);
    }
  return jobs;
}

void sendError(httplib::Response& res, int status, const std::string& code,
               const std::string& message, const std::string& field = {}) {
  json err = {{"code", code}, {"message", message}};
  if (!field.empty()) err["field"] = field;
  res.status = status;
  res.set_content(json{{"error", err}}.dump(), "application/json");
}

int statusFor(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return 400;
    case ErrorCode::kNotFound: return 404;
    case ErrorCode::kLimitExceeded: return 413;
    case ErrorCode::kInvalidModel: return 422;
    case ErrorCode::kGlUnavailable: return 503;
    case ErrorCode::kIo:
    case ErrorCode::kInternal: return 500;
  }
  return 500;
}

void sendError(httplib::Response& res, const Error& e) {
  sendError(res, statusFor(e.code()), errorCodeName(e.code()), e.what(), e.field());
}

void sendJson(httplib::Response& res, const json& j) {
  res.set_content(j.dump(2), "application/json");
}

// Query parameters -> the job document (numbers parsed here so errors name the field).
json jobDocumentFromQuery(const httplib::Request& req) {
  json d = json::object(), camera = json::object(), light = json::object(), params = json::object();
  const auto number = [](const std::string& field, const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0')
      throw Error(ErrorCode::kInvalidArgument, field + " must be a number, got '" + text + "'",
                  field);
    return v;
  };
  const auto integer = [](const std::string& field, const std::string& text) {
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0')
      throw Error(ErrorCode::kInvalidArgument, field + " must be an integer, got '" + text + "'",
                  field);
    return v;
  };
  for (const auto& [key, value] : req.params) {
    if (key == "model" || key == "style" || key == "background")
      d[key] = value;
    else if (key == "width" || key == "height" || key == "samples" || key == "seed")
      d[key] = integer(key, value);
    else if (key == "azimuth" || key == "elevation" || key == "distance" || key == "fov")
      camera[key] = number(key, value);
    else if (key == "ortho")
      camera["ortho"] = value == "1" || value == "true";
    else if (key == "light_azimuth" || key == "light_elevation" || key == "light_intensity")
      light[key.substr(6)] = number(key, value);
    else if (key == "ambient")
      light["ambient"] = number(key, value);
    else if (key.rfind("p.", 0) == 0 && key.size() > 2)
      params[key.substr(2)] = value;
    else if (key == "styles" || key == "columns")
      continue;  // sheets
    else
      throw Error(ErrorCode::kInvalidArgument, "unknown query parameter '" + key + "'", key);
  }
  if (!camera.empty()) d["camera"] = camera;
  if (!light.empty()) d["light"] = light;
  if (!params.empty()) d["params"] = params;
  return d;
}

std::string timingHeader(const RenderOutcome& o, double importMs) {
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "queue;dur=%.2f, import;dur=%.2f, render;dur=%.2f, readback;dur=%.2f, encode;dur=%.2f",
      o.queueMs, importMs, o.renderMs, o.readbackMs, o.encodeMs);
  return buf;
}

std::string nowIso() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

}  // namespace

ApiServer::ApiServer(ServerOptions options)
    : options_(std::move(options)),
      http_(std::make_unique<httplib::Server>()),
      metrics_(std::make_unique<Metrics>()),
      started_(std::chrono::steady_clock::now()) {
  ImportOptions import;
  import.maxTriangles = options_.maxTriangles;
  models_ = std::make_unique<ModelStore>(
      options_.models,
      options_.allowUpload ? options_.dataDir / "uploads" : std::filesystem::path(),
      options_.cacheMb << 20, import);
  responses_ = std::make_unique<LruCache<std::string, std::shared_ptr<const CachedResponse>>>(
      options_.responseCacheMb << 20);
  GlContextOptions gl;
  gl.device = options_.gpu;
  pool_ = std::make_unique<RenderPool>(options_.workers, options_.encoders, options_.queue, gl,
                                       options_.warmup ? warmupJobs() : std::vector<RenderJob>{});
  metrics_->addGauge("atelier_queue_depth", "Jobs waiting for a render worker.",
                     [this] { return static_cast<double>(pool_->queueDepth()); });
  metrics_->addGauge("atelier_models_loaded", "Imported models in the model cache.",
                     [this] { return static_cast<double>(models_->loaded()); });
  metrics_->addGauge("atelier_response_cache_bytes", "Bytes of PNG in the response cache.",
                     [this] { return static_cast<double>(responses_->bytes()); });
  routes();
}

ApiServer::~ApiServer() {
  stop();
}

int ApiServer::bind() {
  const int port = options_.port == 0
                       ? http_->bind_to_any_port(options_.host)
                       : (http_->bind_to_port(options_.host, options_.port) ? options_.port : -1);
  if (port < 0)
    throw Error(ErrorCode::kIo,
                "cannot listen on " + options_.host + ":" + std::to_string(options_.port));
  return port;
}

bool ApiServer::listen() {
  return http_->listen_after_bind();
}

void ApiServer::stop() {
  if (stopping_.exchange(true)) return;
  http_->stop();      // closes the listener; waits for handler threads to finish their requests
  pool_->shutdown();  // drains the queue; contexts destroyed on their threads
}

void ApiServer::routes() {
  httplib::Server& s = *http_;
  const ServerOptions& o = options_;
  s.new_task_queue = [threads = o.threads] {
    return new httplib::ThreadPool(static_cast<size_t>(threads));
  };
  // Headers and body go out in separate writes; with Nagle on, the body waits for the
  // client's delayed ACK (~40 ms per keep-alive request, measured with wrk).
  s.set_tcp_nodelay(true);
  s.set_keep_alive_max_count(100);
  s.set_keep_alive_timeout(o.keepAliveSeconds);  // idle connections give their thread back
  s.set_read_timeout(5, 0);                      // slow clients are cut off
  s.set_write_timeout(10, 0);
  s.set_payload_max_length(std::max(o.maxBodyKb << 10, o.allowUpload ? o.maxUploadMb << 20 : 0));

  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (stopping_) {
      sendError(res, 503, "shutting_down", "the server is shutting down");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (!options_.token.empty() &&
        req.get_header_value("Authorization") != "Bearer " + options_.token) {
      res.set_header("WWW-Authenticate", "Bearer");
      sendError(res, 401, "unauthorized",
                "a valid 'Authorization: Bearer <token>' header is required");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.method == "POST" && req.path != "/api/v1/models" &&
        req.body.size() > (options_.maxBodyKb << 10)) {
      sendError(
          res, 413, "too_large",
          "request body exceeds " + std::to_string(options_.maxBodyKb) + " KiB (--max-body-kb)");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 404)
      sendError(res, 404, "not_found", "no route " + req.method + " " + req.path);
    else if (res.status == 413)
      sendError(res, 413, "too_large", "request body too large");
    else if (res.status == 400)
      sendError(res, 400, "bad_request", "malformed HTTP request");
    else
      sendError(res, res.status, "error", "HTTP error " + std::to_string(res.status));
  });
  s.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        try {
          std::rethrow_exception(ep);
        } catch (const Error& e) {
          sendError(res, e);
        } catch (const std::exception& e) {
          sendError(res, 500, "internal", e.what());
        } catch (...) {
          sendError(res, 500, "internal", "unknown error");
        }
      });
  s.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
    metrics_->countRequest(req.matches.empty() ? req.path : req.matches[0].str().substr(0, 20),
                           res.status);
    if (options_.quiet) return;
    const json line = {{"ts", nowIso()},
                       {"method", req.method},
                       {"path", req.path},
                       {"status", res.status},
                       {"bytes", res.body.size()},
                       {"ms", std::stod(res.get_header_value("X-Atelier-Ms").empty()
                                            ? "0"
                                            : res.get_header_value("X-Atelier-Ms"))},
                       {"style", res.get_header_value("X-Atelier-Style")},
                       {"cache", res.get_header_value("X-Atelier-Cache")}};
    std::fprintf(stderr, "%s\n", line.dump().c_str());
  });

  s.Get("/api/v1/health", [this](const httplib::Request&, httplib::Response& res) {
    const GlInfo& gl = pool_->glInfo();
    sendJson(
        res,
        {{"status", stopping_ ? "shutting_down" : "ok"},
         {"gl",
          {{"vendor", gl.vendor},
           {"renderer", gl.renderer},
           {"version", gl.version},
           {"platform", gl.platform}}},
         {"workers", pool_->workers()},
         {"warm_workers", pool_->warmWorkers()},
         {"queue_depth", pool_->queueDepth()},
         {"queue_capacity", pool_->capacity()},
         {"models_loaded", models_->loaded()},
         {"uptime_s",
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count()}});
  });
  s.Get("/api/v1/styles", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(styleSchemaJson(), "application/json");
  });
  s.Get("/api/v1/openapi.json", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(web::find("openapi.json")), "application/json");
  });
  s.Get("/api/v1/models", [this](const httplib::Request&, httplib::Response& res) {
    json list = json::array();
    for (const ModelRef& m : models_->list()) {
      std::string ext = m.file.extension().string();
      list.push_back({{"id", m.id},
                      {"format", ext.empty() ? "" : ext.substr(1)},
                      {"bytes", std::filesystem::file_size(m.file)}});
    }
    sendJson(res, {{"models", list}, {"uploads", options_.allowUpload}});
  });
  s.Get(R"(/api/v1/models/(.+))", [this](const httplib::Request& req, httplib::Response& res) {
    sendJson(res, models_->describe(models_->resolve(req.matches[1])));
  });
  s.Post("/api/v1/models", [this](const httplib::Request& req, httplib::Response& res) {
    if (!options_.allowUpload)
      return sendError(res, 403, "uploads_disabled",
                       "uploads are off (start the server with --allow-upload)");
    std::string name, bytes;
    if (req.is_multipart_form_data()) {
      if (!req.has_file("file"))
        return sendError(res, 400, "invalid_argument", "multipart upload needs a 'file' field",
                         "file");
      const auto file = req.get_file_value("file");
      name = file.filename;
      bytes = file.content;
    } else {
      name = req.get_param_value("filename");
      bytes = req.body;
      if (name.empty())
        return sendError(res, 400, "invalid_argument", "raw uploads need ?filename=NAME.ext",
                         "filename");
    }
    if (bytes.size() > (options_.maxUploadMb << 20))
      return sendError(
          res, 413, "too_large",
          "upload exceeds " + std::to_string(options_.maxUploadMb) + " MiB (--max-upload-mb)",
          "file");
    if (bytes.empty())
      return sendError(res, 400, "invalid_argument", "the upload is empty", "file");
    const ModelRef ref = models_->storeUpload(name, bytes);
    res.status = 201;
    sendJson(res, models_->describe(ref));
  });

  const auto render = [this](const httplib::Request& req, httplib::Response& res, bool sheet) {
    const auto start = std::chrono::steady_clock::now();
    json doc;
    if (req.method == "POST") {
      try {
        doc = json::parse(req.body);
      } catch (const json::exception& e) {
        return sendError(res, 400, "invalid_json",
                         std::string("the body is not valid JSON: ") + e.what());
      }
    } else {
      doc = jobDocumentFromQuery(req);
    }
    std::vector<std::string> styles;
    int columns = 0;
    if (sheet) {
      json list = doc.is_object() && doc.contains("styles") ? doc["styles"] : json();
      if (req.method == "GET" && req.has_param("styles")) {
        list = json::array();
        std::stringstream in(req.get_param_value("styles"));
        for (std::string item; std::getline(in, item, ',');) list.push_back(item);
      }
      if (list.is_null()) {
        list = json::array();
        for (const StyleInfo& st : styleCatalogue()) list.push_back(st.name);
      }
      if (!list.is_array() || list.empty() || list.size() > 24)
        return sendError(res, 400, "invalid_argument",
                         "styles must be a list of 1 to 24 style or preset names", "styles");
      for (const json& n : list) {
        if (!n.is_string())
          return sendError(res, 400, "invalid_argument", "styles must be names", "styles");
        styles.push_back(n.get<std::string>());
      }
      if (req.method == "GET" && req.has_param("columns"))
        columns = std::atoi(req.get_param_value("columns").c_str());
      if (doc.is_object() && doc.contains("columns"))
        columns = doc["columns"].is_number_integer() ? doc["columns"].get<int>() : -1;
      if (columns < 0 || columns > 24)
        return sendError(res, 400, "invalid_argument", "columns must be in [0, 24]", "columns");
      if (doc.is_object()) {
        doc.erase("styles");
        doc.erase("columns");
      }
    }
    RenderJob job = jobFromJson(doc);
    // Server limits, stricter than the renderer's.
    if (job.width > options_.maxSide || job.height > options_.maxSide)
      throw Error(ErrorCode::kLimitExceeded,
                  "width and height are limited to " + std::to_string(options_.maxSide) +
                      " on this server (--max-side)",
                  job.width > options_.maxSide ? "width" : "height");
    if (static_cast<long long>(job.width) * job.height > options_.maxPixels)
      throw Error(ErrorCode::kLimitExceeded,
                  "width x height is limited to " + std::to_string(options_.maxPixels) +
                      " pixels (--max-pixels)",
                  "width");
    if (job.samples > options_.maxSamples)
      throw Error(ErrorCode::kInvalidArgument,
                  "samples must be in [1, " + std::to_string(options_.maxSamples) +
                      "] on this server (--max-samples)",
                  "samples");
    for (const std::string& st : sheet ? styles : std::vector<std::string>{job.style}) {
      const bool known = std::any_of(styleCatalogue().begin(), styleCatalogue().end(),
                                     [&](const StyleInfo& i) { return i.name == st; }) ||
                         std::any_of(presetCatalogue().begin(), presetCatalogue().end(),
                                     [&](const Preset& p) { return p.name == st; });
      if (!known)
        throw Error(ErrorCode::kNotFound,
                    "unknown style '" + st + "' (GET /api/v1/styles lists them)",
                    sheet ? "styles" : "style");
    }
    json canonical;
    try {
      canonical = canonicalJob(job);
    } catch (const Error& e) {
      const std::string msg = e.what();
      const auto q1 = msg.find("parameter '");
      const std::string field =
          q1 == std::string::npos
              ? "params"
              : "params." + msg.substr(q1 + 11, msg.find('\'', q1 + 11) - q1 - 11);
      throw Error(e.code(), msg, field);
    }
    const ModelRef model = models_->resolve(job.model);
    if (sheet) canonical["sheet"] = {{"styles", styles}, {"columns", columns}};
    const std::string key = sha256Hex(canonical.dump() + "\n" + model.version);
    const std::string etag = "\"" + key.substr(0, 32) + "\"";
    res.set_header("X-Atelier-Style", sheet ? std::string("sheet") : job.style);
    res.set_header("ETag", etag);
    res.set_header("Cache-Control", "public, max-age=300");
    const auto finish = [&](const char* cache) {
      res.set_header("X-Atelier-Cache", cache);
      res.set_header("X-Atelier-Ms", std::to_string(std::chrono::duration<double, std::milli>(
                                                        std::chrono::steady_clock::now() - start)
                                                        .count()));
    };
    if (req.get_header_value("If-None-Match") == etag) {
      res.status = 304;
      return finish("revalidated");
    }
    if (auto cached = responses_->get(key)) {
      metrics_->countCache(true);
      res.set_header("Server-Timing", (*cached)->serverTiming + ", cache;desc=hit");
      res.set_content((*cached)->png, "image/png");
      return finish("hit");
    }
    metrics_->countCache(false);
    double importMs = 0;
    RenderTask task;
    task.scene = models_->scene(model, &importMs);
    task.job = job;
    task.sheetStyles = styles;
    task.sheetColumns = columns;
    task.deadline = start + std::chrono::milliseconds(options_.timeoutMs);
    auto future = pool_->submit(std::move(task));
    if (!future) {
      res.set_header("Retry-After", "1");
      return sendError(res, 429, "queue_full",
                       "the render queue is full (" + std::to_string(pool_->capacity()) +
                           " jobs); retry shortly");
    }
    if (future->wait_until(start + std::chrono::milliseconds(options_.timeoutMs)) !=
        std::future_status::ready)
      return sendError(
          res, 504, "timeout",
          "the render did not finish within " + std::to_string(options_.timeoutMs) + " ms");
    RenderOutcome out = future->get();
    if (out.timedOut)
      return sendError(res, 504, "timeout", "the render waited in the queue past the deadline");
    if (out.error) return sendError(res, *out.error);
    metrics_->observeRender(sheet ? "sheet" : canonical["style"].get<std::string>(),
                            (out.renderMs + out.readbackMs) / 1000.0, out.encodeMs / 1000.0);
    auto entry = std::make_shared<CachedResponse>();
    entry->png.assign(out.png.begin(), out.png.end());
    entry->etag = etag;
    entry->serverTiming = timingHeader(out, importMs);
    responses_->put(key, entry, entry->png.size());
    res.set_header("Server-Timing", entry->serverTiming);
    res.set_content(entry->png, "image/png");
    finish("miss");
  };
  s.Post("/api/v1/render",
         [render](const httplib::Request& q, httplib::Response& r) { render(q, r, false); });
  s.Get("/api/v1/render",
        [render](const httplib::Request& q, httplib::Response& r) { render(q, r, false); });
  s.Post("/api/v1/sheet",
         [render](const httplib::Request& q, httplib::Response& r) { render(q, r, true); });
  s.Get("/api/v1/sheet",
        [render](const httplib::Request& q, httplib::Response& r) { render(q, r, true); });

  s.Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(metrics_->render(), "text/plain; version=0.0.4");
  });
  // The web client (web/, embedded at build time).
  s.Get(R"(/([a-z0-9_\-]*\.?[a-z]*))", [](const httplib::Request& req, httplib::Response& res) {
    std::string name = req.matches[1];
    if (name.empty()) name = "index.html";
    const std::string_view body = web::find(name);
    if (body.empty() || name == "openapi.json")
      return sendError(res, 404, "not_found", "no file /" + name);
    const std::string ext = name.substr(name.rfind('.') + 1);
    const char* type = ext == "html"  ? "text/html; charset=utf-8"
                       : ext == "js"  ? "text/javascript"
                       : ext == "css" ? "text/css"
                       : ext == "svg" ? "image/svg+xml"
                                      : "application/octet-stream";
    res.set_header("Cache-Control", "no-cache");
    res.set_content(std::string(body), type);
  });
}

}  // namespace atelier::server
