// The models a server renders: the list, one model's description, and uploads.
#include "api_context.hpp"
#include "atelier/http/error_response.hpp"
#include "atelier/http/http_error.hpp"
#include "atelier/http/multipart.hpp"
#include "atelier/http/utf8.hpp"
#include "json_response.hpp"
#include "model_store.hpp"
#include "upload_bundle.hpp"

namespace atelier::server {

namespace {

// The upload's files: multipart "file" fields (one or several), or the raw body (any content
// type) with ?filename=. Files named *.zip are unpacked in their place. Every name a client
// sent, whatever the form, goes through uploadPath before anything else sees it.
struct Upload {
  std::vector<UploadFile> files;
  std::string main;  // ?main= or a "main" field: which model to render
};

Upload uploadOf(const http::Request& req, const UploadLimits& limits) {
  Upload up;
  up.main = req.param("main").value_or("");
  std::vector<std::pair<std::string, std::string_view>> parts;
  const std::optional<std::string> boundary =
      http::multipartBoundary(req.header("content-type").value_or(""));
  if (!boundary) {
    const auto name = req.param("filename");
    if (!name || name->empty())
      throw Error(ErrorCode::kInvalidArgument,
                  "raw uploads need ?filename=NAME.ext (or send multipart/form-data with "
                  "'file' fields)",
                  "filename");
    parts.emplace_back(*name, req.body);
  } else {
    for (const http::FormPart& part :
         http::parseMultipart(req.body, *boundary, limits.maxFiles + 1)) {
      if (part.name == "main" && part.filename.empty()) up.main = std::string(part.content);
      if (part.name != "file") continue;
      if (part.filename.empty())
        throw Error(ErrorCode::kInvalidArgument, "a 'file' field has no filename", "file");
      parts.emplace_back(part.filename, part.content);
    }
    if (parts.empty())
      throw Error(ErrorCode::kInvalidArgument, "multipart upload needs a 'file' field", "file");
  }
  const auto isZip = [](const std::string& name) {
    return name.size() > 4 && (name.ends_with(".zip") || name.ends_with(".ZIP"));
  };
  std::size_t total = 0;  // bytes of up.files: a zip may unpack only to what the limit leaves
  for (const auto& [name, bytes] : parts) {
    if (bytes.empty())
      throw Error(ErrorCode::kInvalidArgument,
                  "the uploaded file '" + http::printable(name) + "' is empty", "file");
    if (!isZip(name)) {
      const std::string path = uploadPath(name);
      if (!path.empty()) up.files.push_back({path, std::string(bytes)});
      total += bytes.size();
      continue;
    }
    UploadLimits left = limits;
    left.maxBytes = limits.maxBytes - std::min(total, limits.maxBytes);
    left.maxFiles = limits.maxFiles - std::min(up.files.size(), limits.maxFiles);
    for (UploadFile& f : unpackZip(bytes, left)) {
      total += f.bytes.size();
      up.files.push_back(std::move(f));
    }
  }
  if (up.files.size() > limits.maxFiles)
    throw Error(ErrorCode::kLimitExceeded,
                "the upload holds more than " + std::to_string(limits.maxFiles) + " files", "file");
  return up;
}

// Waiting for an importer ends with the request's deadline, counted from its arrival.
std::chrono::steady_clock::time_point deadlineOf(const http::Request& req,
                                                 const ServerOptions& options) {
  const auto from = req.received == std::chrono::steady_clock::time_point()
                        ? std::chrono::steady_clock::now()
                        : req.received;
  return from + std::chrono::milliseconds(options.timeoutMs);
}

}  // namespace

void addModelRoutes(http::Router& router, ApiContext& api) {
  router.add("GET", "/api/v1/models",
             [&api](http::Request&, const http::Responder& respond) {
               nlohmann::json list = nlohmann::json::array();
               for (const ModelRef& m : api.models.list()) {
                 std::string ext = m.file.extension().string();
                 std::error_code ec;
                 list.push_back({{"id", m.id},
                                 {"name", displayName(m.id)},
                                 {"uploaded", m.id.rfind("uploads/", 0) == 0},
                                 {"format", ext.empty() ? "" : ext.substr(1)},
                                 {"bytes", std::filesystem::file_size(m.file, ec)}});
               }
               respond(jsonResponse({{"models", list}, {"uploads", api.options.allowUpload}}));
             },
             {});
  router.add("GET", "/api/v1/models/{id...}",
             [&api](http::Request& req, const http::Responder& respond) {
               respond(jsonResponse(api.models.describe(api.models.resolve(req.pathParams[0]),
                                                        deadlineOf(req, api.options))));
             },
             {});
  const ServerOptions& o = api.options;
  router.add(
      "POST", "/api/v1/models",
      [&api](http::Request& req, const http::Responder& respond) {
        if (!api.options.allowUpload)
          return respond(http::errorResponse(
              403, "uploads_disabled", "uploads are off (start the server with --allow-upload)"));
        const UploadLimits limits{.maxFiles = 256, .maxBytes = api.options.maxUploadMb << 20};
        Upload up = uploadOf(req, limits);
        const std::size_t main = mainModelIndex(up.files, up.main);
        const ModelRef ref =
            api.models.storeBundle(std::move(up.files), main, deadlineOf(req, api.options));
        respond(jsonResponse(api.models.describe(ref), 201));
      },
      // Without uploads the body is refused unread (403 comes from the handler for small ones).
      {.bodyLimit = o.allowUpload ? o.maxUploadMb << 20 : o.maxBodyKb << 10, .runInline = false});
}

}  // namespace atelier::server
