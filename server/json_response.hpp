#pragma once
// JSON answers of the API: documents, and atelier::Error mapped to its HTTP status.
#include <nlohmann/json.hpp>

#include "atelier/error.hpp"
#include "http/message.hpp"

namespace atelier::server {

// 200 (or `status`) with the document, pretty-printed; ill-formed UTF-8 is replaced.
http::Response jsonResponse(const nlohmann::json& document, int status = 200);

// 400 invalid argument, 404 not found, 413 limit, 422 invalid model, 503 no GL, 507 disk full
// (kIo with "no space"), 500 otherwise; the error's code name, message and field.
http::Response errorResponseFor(const Error& error);
int statusFor(ErrorCode code);

}  // namespace atelier::server
