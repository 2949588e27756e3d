// The JSON body of POST /api/v1/render and /api/v1/sheet to a job (and its canonical form).
#include <cstdint>
#include <string>

#include "atelier/error.hpp"
#include "atelier/job_json.hpp"
#include "http/http_error.hpp"
#include "job_request.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  atelier::http::Request req;
  req.method = "POST";
  req.body.assign(reinterpret_cast<const char*>(data), size);
  for (const bool sheet : {false, true}) {
    try {
      const atelier::server::RenderRequest r = atelier::server::parseRenderRequest(req, sheet);
      atelier::server::checkServerLimits(r, atelier::server::ServerOptions{});
      (void)atelier::canonicalJob(r.job).dump();
    } catch (const atelier::Error&) {
    } catch (const atelier::http::HttpError&) {
    }
  }
  return 0;
}
