#pragma once
// The JSON error body every failure gets: {"error": {"code", "message", "field", "detail"}}
// (field and detail only when not empty), never cacheable. Safe for any bytes: ill-formed UTF-8
// in a message, field or detail is replaced.
#include <string>

#include "atelier/http/message.hpp"

namespace atelier::http {

class HttpError;

Response errorResponse(int status, const std::string& code, const std::string& message,
                       const std::string& field = {}, const std::string& detail = {});
Response errorResponse(const HttpError& error);

}  // namespace atelier::http
