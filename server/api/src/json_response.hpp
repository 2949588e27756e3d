#pragma once
// JSON answers of the API: documents, and atelier::Error mapped to its HTTP status.
#include <nlohmann/json.hpp>

#include "atelier/core/error.hpp"
#include "atelier/http/message.hpp"

namespace atelier::server {

// 200 (or `status`) with the document, pretty-printed; ill-formed UTF-8 is replaced.
http::Response jsonResponse(const nlohmann::json& document, int status = 200);

// 400 invalid argument, 404 not found, 413 limit, 422 invalid model, 503 no GL, 507 disk full
// (kIo with "no space"), 500 otherwise; the error's code name, message and field.
http::Response errorResponseFor(const Error& error);

// The answer for the exception being handled (call inside a catch block): HttpError and Error
// as themselves, bad_alloc a 503, anything else a 500 whose text is logged (prefixed with
// `where`) and not sent, since library messages may hold server paths.
http::Response responseForCurrentException(const std::string& where);
int statusFor(ErrorCode code);

}  // namespace atelier::server
