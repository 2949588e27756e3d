// The GET query of /api/v1/render and /api/v1/sheet to a job: target decoding, query
// parameters, the job document, validation, canonical form and the server's limits.
#include <cstdint>
#include <string>

#include "atelier/error.hpp"
#include "atelier/job_json.hpp"
#include "http/http_error.hpp"
#include "http/target.hpp"
#include "job_request.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const bool sheet = size > 0 && (data[0] & 1);
  try {
    atelier::http::Request req;
    req.method = "GET";
    const atelier::http::Target t = atelier::http::parseTarget("/api/v1/render?" + text);
    req.query = t.query;
    const atelier::server::RenderRequest r = atelier::server::parseRenderRequest(req, sheet);
    atelier::server::checkServerLimits(r, atelier::server::ServerOptions{});
    (void)atelier::canonicalJob(r.job).dump();
  } catch (const atelier::Error&) {
  } catch (const atelier::http::HttpError&) {
  }
  return 0;
}
