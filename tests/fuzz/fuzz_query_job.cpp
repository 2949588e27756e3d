// The GET query of /api/v1/render and /api/v1/sheet to a job: target decoding, query
// parameters, the job document, validation, canonical form and the server's limits.
#include <cstdint>
#include <string>

#include "render_request_check.hpp"
#include "target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  atelier::http::Request req;
  req.method = "GET";
  try {
    req.query = atelier::http::parseTarget("/api/v1/render?" + text).query;
  } catch (const atelier::http::HttpError&) {
    return 0;
  }
  atelier::fuzz::parseAndCheck(req, size > 0 && (data[0] & 1));
  return 0;
}
