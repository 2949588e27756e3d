#include "job_request.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <optional>

#include "atelier/core/camera.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/job_json.hpp"
#include "atelier/core/render_passes.hpp"
#include "atelier/core/sheet.hpp"
#include "atelier/core/styles.hpp"
#include "atelier/core/turntable.hpp"
#include "atelier/http/http_error.hpp"

namespace atelier::server {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxSheetStyles = 24;

[[noreturn]] void invalid(const std::string& field, const std::string& what) {
  throw Error(ErrorCode::kInvalidArgument, field + " " + what, field);
}

double number(const std::string& field, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    invalid(field, "must be a number, got '" + text + "'");
  return v;
}

long long integer(const std::string& field, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    invalid(field, "must be an integer, got '" + text + "'");
  return v;
}

// The sheet's styles and columns, taken out of the document (POST) or the query (GET).
void takeSheetFields(json& doc, const http::Request& req, RenderRequest& out) {
  json list = doc.contains("styles") ? doc["styles"] : json();
  if (const auto styles = req.method == "GET" ? req.param("styles") : std::nullopt) {
    list = json::array();
    std::string item;
    for (char c : *styles + ",") {
      if (c != ',') {
        item += c;
        continue;
      }
      list.push_back(item);
      item.clear();
    }
  }
  if (list.is_null()) {
    list = json::array();
    for (const StyleInfo& st : styleCatalogue()) list.push_back(st.name);
  }
  if (!list.is_array() || list.empty() || list.size() > kMaxSheetStyles)
    invalid("styles",
            "must be a list of 1 to " + std::to_string(kMaxSheetStyles) + " style or preset names");
  for (const json& n : list) {
    if (!n.is_string()) invalid("styles", "must be names");
    out.sheetStyles.push_back(n.get<std::string>());
  }
  long long columns = 0;
  if (const auto text = req.method == "GET" ? req.param("columns") : std::nullopt)
    columns = integer("columns", *text);
  if (doc.contains("columns")) {
    if (!doc["columns"].is_number_integer()) invalid("columns", "must be an integer");
    columns = doc["columns"].get<long long>();
  }
  if (columns < 0 || columns > static_cast<long long>(kMaxSheetStyles))
    invalid("columns", "must be in [0, " + std::to_string(kMaxSheetStyles) + "]");
  out.sheetColumns = static_cast<int>(columns);
  doc.erase("styles");
  doc.erase("columns");
}

// The output format and quality, taken out of the document (POST) or the query (GET).
void takeOutputFields(json& doc, const http::Request& req, RenderRequest& out) {
  std::optional<std::string> format = req.method == "GET" ? req.param("format") : std::nullopt;
  if (doc.contains("format")) {
    if (!doc["format"].is_string()) invalid("format", "must be png, webp or jpeg");
    format = doc["format"].get<std::string>();
  }
  if (format) {
    out.encoding.format = imageFormatNamed(*format, "format");
    out.formatNamed = true;
  }
  std::optional<long long> quality;
  if (const auto text = req.method == "GET" ? req.param("quality") : std::nullopt)
    quality = integer("quality", *text);
  if (doc.contains("quality")) {
    if (!doc["quality"].is_number_integer()) invalid("quality", "must be an integer");
    quality = doc["quality"].get<long long>();
  }
  if (quality && (*quality < 0 || *quality > 100)) invalid("quality", "must be in [0, 100]");
  if (quality) out.encoding.quality = static_cast<int>(*quality);
  if (out.encoding.quality != -1 && !out.formatNamed)
    invalid("quality", "needs format=webp or format=jpeg");
  validateEncodeOptions(out.encoding);
  doc.erase("format");
  doc.erase("quality");
}

// A POST's job is its body; its query may name the model too, so that a balancer can hash
// POSTs by ?model= as it hashes GETs. Anything else there would be silently ignored: refused.
void takeQueryModel(const http::Request& req, json& doc) {
  int models = 0;
  for (const auto& [key, value] : req.query) {
    if (key != "model")
      invalid(key,
              "is not taken from a POST's query: the job is its body (the query may name "
              "only the model, for a balancer's hash)");
    ++models;
  }
  if (models > 1) invalid("model", "is named more than once in the query");
  const auto model = req.param("model");
  if (!model || !doc.is_object()) return;
  if (!doc.contains("model"))
    doc["model"] = *model;
  else if (!(doc["model"].is_string() && doc["model"].get<std::string>() == *model))
    invalid("model", "in the query differs from the body's");
}

}  // namespace

bool parseBoolean(const std::string& field, const std::string& text) {
  if (text == "1" || text == "true" || text == "yes" || text == "on") return true;
  if (text == "0" || text == "false" || text == "no" || text == "off") return false;
  invalid(field, "must be true or false (1/0, yes/no, on/off), got '" + text + "'");
}

namespace {

enum class Kind { kText, kInteger, kNumber, kBoolean };

// Each query parameter of a render: its kind and where it goes in the job document.
struct QueryField {
  const char* name;
  Kind kind;
  const char* section;  // "" (top level), "camera" or "light"
  const char* key;      // its name in that section
};

constexpr QueryField kQueryFields[] = {
    {"model", Kind::kText, "", "model"},
    {"style", Kind::kText, "", "style"},
    {"width", Kind::kInteger, "", "width"},
    {"height", Kind::kInteger, "", "height"},
    {"azimuth", Kind::kNumber, "camera", "azimuth"},
    {"elevation", Kind::kNumber, "camera", "elevation"},
    {"distance", Kind::kNumber, "camera", "distance"},
    {"fov", Kind::kNumber, "camera", "fov"},
    {"ortho", Kind::kBoolean, "camera", "ortho"},
    {"background", Kind::kText, "", "background"},
    {"samples", Kind::kInteger, "", "samples"},
    {"seed", Kind::kInteger, "", "seed"},
    {"light_azimuth", Kind::kNumber, "light", "azimuth"},
    {"light_elevation", Kind::kNumber, "light", "elevation"},
    {"light_intensity", Kind::kNumber, "light", "intensity"},
    {"ambient", Kind::kNumber, "light", "ambient"},
    {"fit", Kind::kText, "camera", "fit"},
    {"margin", Kind::kNumber, "camera", "margin"},
    {"view", Kind::kText, "camera", "view"},
    {"orbit", Kind::kText, "camera", "orbit"},
    {"environment", Kind::kText, "", "environment"},
    {"up_axis", Kind::kText, "", "up_axis"},
    {"pass", Kind::kText, "", "pass"},
};

}  // namespace

std::vector<std::string> renderQueryParameters(bool sheet) {
  std::vector<std::string> names;
  for (const QueryField& f : kQueryFields)
    if (!(sheet && std::string(f.name) == "pass")) names.emplace_back(f.name);  // stills only
  names.emplace_back("p.NAME");
  names.insert(names.end(), {"format", "quality"});
  if (sheet) names.insert(names.end(), {"styles", "columns"});
  return names;
}

json jobDocumentFromQuery(const http::Fields& query, bool sheet) {
  json d = json::object();
  for (const auto& [key, value] : query) {
    const QueryField* field = nullptr;
    for (const QueryField& f : kQueryFields)
      if (key == f.name) field = &f;
    if (field) {
      json& section = *field->section ? d[field->section] : d;
      json& slot = section[field->key];
      switch (field->kind) {
        case Kind::kText: slot = value; break;
        case Kind::kInteger: slot = integer(key, value); break;
        case Kind::kNumber: slot = number(key, value); break;
        case Kind::kBoolean: slot = parseBoolean(key, value); break;
      }
    } else if (key.rfind("p.", 0) == 0 && key.size() > 2) {
      d["params"][key.substr(2)] = value;
    } else if (key == "format" || key == "quality") {                // the output's, taken apart
    } else if (!(sheet && (key == "styles" || key == "columns"))) {  // those the sheet takes
      throw Error(ErrorCode::kInvalidArgument, "unknown query parameter '" + key + "'", key);
    }
  }
  return d;
}

RenderRequest parseRenderRequest(const http::Request& req, bool sheet) {
  json doc;
  if (req.method == "POST") {
    doc = json::parse(req.body, nullptr, false);
    if (doc.is_discarded())
      throw http::HttpError(400, "invalid_json",
                            "the body is not valid JSON (RFC 8259, UTF-8): a job document "
                            "{\"model\": ...} is expected",
                            "body");
    takeQueryModel(req, doc);
  } else {
    doc = jobDocumentFromQuery(req.query, sheet);
  }
  if (!doc.is_object())
    throw Error(ErrorCode::kInvalidArgument, "the job must be a JSON object", "body");
  RenderRequest out;
  out.sheet = sheet;
  if (sheet) takeSheetFields(doc, req, out);
  takeOutputFields(doc, req, out);
  // The API answers one image: pass= names it (a batch manifest's "passes" writes several).
  if (doc.contains("passes"))
    throw Error(ErrorCode::kInvalidArgument,
                "passes is for batch manifests: a request answers one image, named by pass "
                "(beauty, depth, normal, mask, id, material)",
                "passes");
  if (doc.contains("pass")) {
    const json name = doc["pass"];
    doc.erase("pass");
    if (sheet) throw Error(ErrorCode::kInvalidArgument, "a sheet has no passes", "pass");
    if (!name.is_string() || name.get<std::string>().find(',') != std::string::npos)
      throw Error(ErrorCode::kInvalidArgument,
                  "pass must be one of beauty, depth, normal, mask, id, material", "pass");
    out.pass = passesNamed(name.get<std::string>(), "pass");
    if (out.pass && out.formatNamed && out.encoding.format != ImageFormat::kPng)
      throw Error(ErrorCode::kInvalidArgument,
                  "a pass is a PNG (16-bit for depth): leave format out or give png", "format");
  }
  out.job = jobFromJson(doc);
  out.job.passes = out.pass;
  out.encoding.matte = matteOf(out.job.background);
  // The job's own style is resolved (and checked) by canonicalJob; a sheet's by resolveStyle,
  // its error pointed at the styles list.
  for (const std::string& st : out.sheetStyles) {
    try {
      resolveStyle(st, {});
    } catch (const Error& e) {
      throw Error(e.code(), e.what(), "styles");
    }
  }
  out.canonical = canonicalJob(out.job);
  return out;
}

TurntableRequest parseTurntableRequest(const http::Request& req) {
  TurntableRequest out;
  http::Request still = req;
  json turn = json::object();
  bool fitGiven = false;
  if (req.method == "POST") {
    json doc = json::parse(req.body, nullptr, false);
    if (doc.is_object()) {
      for (const char* k : {"frames", "fps", "format", "quality"})
        if (doc.contains(k)) {
          turn[k] = doc[k];
          doc.erase(k);
        }
      fitGiven =
          doc.contains("camera") && doc["camera"].is_object() && doc["camera"].contains("fit");
      still.body = doc.dump();
    }
  } else {
    still.query.clear();
    for (const auto& [key, value] : req.query) {
      if (key == "frames" || key == "quality")
        turn[key] = integer(key, value);
      else if (key == "fps")
        turn[key] = number(key, value);
      else if (key == "format")
        turn[key] = value;
      else
        still.query.emplace_back(key, value);
      fitGiven |= key == "fit";
    }
  }
  out.still = parseRenderRequest(still, false);
  if (out.still.pass) invalid("pass", "a turntable has no passes");
  if (turn.contains("frames")) {
    if (!turn["frames"].is_number_integer()) invalid("frames", "must be an integer");
    const long long f = turn["frames"].get<long long>();
    checkTurntableFrames(f);
    out.frames = static_cast<int>(f);
  }
  if (turn.contains("fps")) {
    if (!turn["fps"].is_number()) invalid("fps", "must be a number");
    out.fps = turn["fps"].get<double>();
    if (!(out.fps > 0 && out.fps <= 60)) invalid("fps", "must be in (0, 60]");
  }
  if (turn.contains("format") &&
      !(turn["format"].is_string() && turn["format"].get<std::string>() == "webp"))
    invalid("format", "must be webp (animated; MP4 and GIF: atelier turntable)");
  if (turn.contains("quality")) {
    if (!turn["quality"].is_number_integer()) invalid("quality", "must be an integer");
    const long long q = turn["quality"].get<long long>();
    if (q < 0 || q > 100) invalid("quality", "must be in [0, 100]");
    out.quality = static_cast<int>(q);
  }
  // The turn keeps one scale from every side: the bounding sphere frames it.
  if (!fitGiven) {
    out.still.job.camera.fit = CameraSpec::Fit::kSphere;
    out.still.canonical = canonicalJob(out.still.job);
  }
  return out;
}

void checkServerLimits(const TurntableRequest& r, const ServerOptions& o) {
  checkServerLimits(r.still, o);
  const long long pixels =
      static_cast<long long>(r.still.job.width) * r.still.job.height * r.frames;
  if (pixels > o.maxTurntablePixels)
    throw Error(ErrorCode::kLimitExceeded,
                "frames x width x height (" + std::to_string(pixels) + ") is limited to " +
                    std::to_string(o.maxTurntablePixels) +
                    " pixels on this server (--max-turntable-pixels)",
                "frames");
}

void checkServerLimits(const RenderRequest& r, const ServerOptions& o) {
  const RenderJob& job = r.job;
  if (job.width > o.maxSide || job.height > o.maxSide)
    throw Error(ErrorCode::kLimitExceeded,
                "width and height are limited to " + std::to_string(o.maxSide) +
                    " on this server (--max-side)",
                job.width > o.maxSide ? "width" : "height");
  // A sheet draws every cell at the job's size: all of them count.
  const long long cells = r.sheet ? static_cast<long long>(r.sheetStyles.size()) : 1;
  const long long pixels = static_cast<long long>(job.width) * job.height * cells;
  if (pixels > o.maxPixels)
    throw Error(ErrorCode::kLimitExceeded,
                (r.sheet ? "cells x width x height (" : "width x height (") +
                    std::to_string(pixels) + ") is limited to " + std::to_string(o.maxPixels) +
                    " pixels on this server (--max-pixels)",
                r.sheet ? "styles" : "width");
  if (r.sheet)  // its size is known before any cell is drawn
    sheetSize(job.width, job.height, static_cast<int>(r.sheetStyles.size()), r.sheetColumns);
  if (job.samples > o.maxSamples)
    throw Error(ErrorCode::kInvalidArgument,
                "samples must be in [1, " + std::to_string(o.maxSamples) +
                    "] on this server (--max-samples)",
                "samples");
}

}  // namespace atelier::server
