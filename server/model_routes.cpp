// The models a server renders: the list, one model's description, and uploads.
#include "api_context.hpp"
#include "http/error_response.hpp"
#include "http/http_error.hpp"
#include "http/multipart.hpp"
#include "json_response.hpp"
#include "model_store.hpp"

namespace atelier::server {

namespace {

// The upload's file name and bytes: a multipart "file" field, or the raw body (any content
// type) with ?filename=.
std::pair<std::string, std::string_view> uploadOf(const http::Request& req) {
  const std::optional<std::string> boundary =
      http::multipartBoundary(req.header("content-type").value_or(""));
  if (!boundary) {
    const auto name = req.param("filename");
    if (!name || name->empty())
      throw Error(ErrorCode::kInvalidArgument,
                  "raw uploads need ?filename=NAME.ext (or send multipart/form-data with a "
                  "'file' field)",
                  "filename");
    return {*name, req.body};
  }
  for (const http::FormPart& part : http::parseMultipart(req.body, *boundary))
    if (part.name == "file") {
      if (part.filename.empty())
        throw Error(ErrorCode::kInvalidArgument, "the 'file' field has no filename", "file");
      return {part.filename, part.content};
    }
  throw Error(ErrorCode::kInvalidArgument, "multipart upload needs a 'file' field", "file");
}

}  // namespace

void addModelRoutes(http::Router& router, ApiContext& api) {
  router.add("GET", "/api/v1/models",
             [&api](http::Request&, http::Responder respond) {
               nlohmann::json list = nlohmann::json::array();
               for (const ModelRef& m : api.models.list()) {
                 std::string ext = m.file.extension().string();
                 std::error_code ec;
                 list.push_back({{"id", m.id},
                                 {"format", ext.empty() ? "" : ext.substr(1)},
                                 {"bytes", std::filesystem::file_size(m.file, ec)}});
               }
               respond(jsonResponse({{"models", list}, {"uploads", api.options.allowUpload}}));
             },
             {});
  router.add("GET", "/api/v1/models/{id...}",
             [&api](http::Request& req, http::Responder respond) {
               respond(jsonResponse(api.models.describe(api.models.resolve(req.pathParams[0]))));
             },
             {});
  const ServerOptions& o = api.options;
  router.add(
      "POST", "/api/v1/models",
      [&api](http::Request& req, http::Responder respond) {
        if (!api.options.allowUpload)
          return respond(http::errorResponse(
              403, "uploads_disabled", "uploads are off (start the server with --allow-upload)"));
        const auto [name, bytes] = uploadOf(req);
        if (bytes.empty()) throw Error(ErrorCode::kInvalidArgument, "the upload is empty", "file");
        const ModelRef ref = api.models.storeUpload(name, std::string(bytes));
        respond(jsonResponse(api.models.describe(ref), 201));
      },
      // Without uploads the body is refused unread (403 comes from the handler for small ones).
      {.bodyLimit = o.allowUpload ? o.maxUploadMb << 20 : o.maxBodyKb << 10, .runInline = false});
}

}  // namespace atelier::server
