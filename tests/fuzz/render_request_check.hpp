#pragma once
// What the query and JSON fuzz targets do with a request: parse it as the render handler does
// and check the server's limits. The errors a request may raise are expected; anything else
// (a crash, another exception) is a finding.
#include "atelier/core/error.hpp"
#include "atelier/http/http_error.hpp"
#include "job_request.hpp"

namespace atelier::fuzz {

inline void parseAndCheck(const http::Request& request, bool sheet) {
  try {
    const server::RenderRequest r = server::parseRenderRequest(request, sheet);
    server::checkServerLimits(r, server::ServerOptions{});
    (void)r.canonical.dump();
  } catch (const Error&) {
  } catch (const http::HttpError&) {
  }
}

}  // namespace atelier::fuzz
