#include "json_response.hpp"

#include <cstdio>
#include <new>

#include "atelier/core/log_event.hpp"
#include "atelier/http/error_response.hpp"
#include "atelier/http/http_error.hpp"

namespace atelier::server {

http::Response jsonResponse(const nlohmann::json& document, int status) {
  http::Response r;
  r.status = status;
  r.contentType = "application/json";
  r.body = document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

int statusFor(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return 400;
    case ErrorCode::kNotFound: return 404;
    case ErrorCode::kLimitExceeded: return 413;
    case ErrorCode::kInvalidModel: return 422;
    case ErrorCode::kGlUnavailable: return 503;
    case ErrorCode::kNoSpace: return 507;
    case ErrorCode::kTimeout: return 504;
    case ErrorCode::kIo:
    case ErrorCode::kInternal: return 500;
  }
  return 500;
}

http::Response errorResponseFor(const Error& e) {
  // The detail (the importer's own words) is for developers: the message alone says what is wrong.
  return http::errorResponse(statusFor(e.code()), errorCodeName(e.code()), e.what(), e.field(),
                             e.detail());
}

http::Response responseForCurrentException(const std::string& where) {
  try {
    throw;
  } catch (const http::HttpError& e) {
    return http::errorResponse(e);
  } catch (const Error& e) {
    return errorResponseFor(e);
  } catch (const std::bad_alloc&) {
    return http::errorResponse(503, "out_of_memory",
                               "the server ran out of memory for this request");
  } catch (const std::exception& e) {
    logEvent("error", "internal_error", where + ": " + e.what());
    return http::errorResponse(500, "internal", "internal error (logged on the server)");
  } catch (...) {
    return http::errorResponse(500, "internal", "internal error");
  }
}

}  // namespace atelier::server
