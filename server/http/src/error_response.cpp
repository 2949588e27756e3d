#include "atelier/http/error_response.hpp"

#include <nlohmann/json.hpp>

#include "atelier/http/http_error.hpp"
#include "atelier/http/utf8.hpp"

namespace atelier::http {

Response errorResponse(int status, const std::string& code, const std::string& message,
                       const std::string& field, const std::string& detail) {
  nlohmann::json err = {{"code", code}, {"message", printable(message, 1000)}};
  if (!field.empty()) err["field"] = printable(field);
  if (!detail.empty()) err["detail"] = printable(detail, 1000);
  Response r;
  r.status = status;
  r.contentType = "application/json";
  r.body =
      nlohmann::json{{"error", err}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  // An error is never the image: no shared cache may keep it, no validator is sent.
  r.set("Cache-Control", "no-store");
  return r;
}

Response errorResponse(const HttpError& error) {
  return errorResponse(error.status(), error.code(), error.what(), error.field());
}

}  // namespace atelier::http
