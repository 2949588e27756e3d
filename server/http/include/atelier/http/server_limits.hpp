#pragma once
// What one client may cost the server: every bound the transport enforces.
#include <chrono>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "atelier/http/client_address.hpp"

namespace atelier::http {

struct ServerLimits {
  std::size_t maxHeadBytes = 16 << 10;  // request line + headers (431 beyond)
  std::size_t maxHeaders = 100;         // header fields (431 beyond)
  std::size_t maxConnections = 4096;    // open connections; idle ones are closed first, then 503
  std::chrono::milliseconds headTimeout{10000};   // the whole head, from its first byte (408)
  std::chrono::milliseconds bodyTimeout{60000};   // the whole body (408)
  std::chrono::milliseconds keepAlive{5000};      // idle between requests, then closed
  std::chrono::milliseconds writeTimeout{30000};  // the whole response
  std::chrono::milliseconds writeStall{10000};    // no byte of it taken for this long: cut
  // Request bodies held at once, all connections together, counted as their bytes arrive: a
  // body that would pass it is a 503 (at once when its declared length alone passes it).
  std::size_t maxBodyMemory = std::size_t{256} << 20;
  // Response bodies being written, all connections together, each buffer once (many slow
  // readers of one cached image count it once): a large response past it is a 503 instead.
  std::size_t maxResponseMemory = std::size_t{256} << 20;
  int ioThreads = 2;        // socket work: reads, writes, cheap inline routes
  int handlerThreads = 16;  // handlers that may block (imports, uploads)
  // Set on every response (X-Atelier-Instance) but the fixed 503 written to a connection over
  // maxConnections.
  std::vector<std::pair<std::string, std::string>> responseHeaders;
  // Peers whose X-Forwarded-For / Forwarded name the client (Request::peer): the balancers.
  TrustedProxies trustedProxies;
  ForwardedHeader forwardedHeader = ForwardedHeader::kXForwardedFor;  // the one they write
};

}  // namespace atelier::http
