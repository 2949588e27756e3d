#pragma once
// A parsed HTTP request and the response to it: plain values, no socket. The transport
// (http_server) fills Request; handlers fill Response.
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace atelier::http {

using Fields = std::vector<std::pair<std::string, std::string>>;

struct Request {
  std::string method;                   // "GET", "POST", ...
  std::string target;                   // as sent (percent-encoded), for logs
  std::string path;                     // decoded, valid UTF-8, no NUL
  Fields query;                         // decoded names and values, valid UTF-8, in order
  Fields headers;                       // names lower case, values as sent (valid UTF-8)
  std::string body;                     // empty until the body is read
  std::string route;                    // the matched route's template ("unmatched" when none)
  std::vector<std::string> pathParams;  // the route's {placeholders}, decoded
  int routeIndex = -1;                  // the matched route in its Router (set by the application)
  std::size_t bodyLimit = 0;            // the largest body the route accepts
  bool runInline = false;               // cheap route: run on the I/O thread, never queued
  // A HEAD request, handled as the GET it names (method says "GET"): the transport sends the
  // GET's headers, Content-Length included, and no body.
  bool headOnly = false;
  // The client's address (set by the transport): the TCP peer's, or from a trusted proxy the
  // client it names (client_address.hpp). Canonical form.
  std::string peer;
  // X-Request-Id: the client's when well-formed, else generated (request_id.hpp); every
  // response of the transport carries it back.
  std::string requestId;
  // When the request was complete (set by the transport): deadlines count from here, so the
  // time it waited for a thread counts too. Unset (epoch) outside the transport.
  std::chrono::steady_clock::time_point received;
  // Set by the transport when the client closes its connection while the request is being
  // handled: work queued for it can be dropped (null outside the transport).
  std::shared_ptr<std::atomic<bool>> clientGone;

  // The first header named `name` (lower case), or nullopt.
  std::optional<std::string> header(std::string_view name) const;
  // The query parameter `name`, or nullopt.
  std::optional<std::string> param(std::string_view name) const;
};

struct Response {
  int status = 200;
  Fields headers;  // besides Content-Type and Content-Length, which the transport writes
  std::string contentType;
  std::string body;
  // Bytes someone else keeps (the response cache), sent without a copy: when set, `body` is
  // not sent. A thousand slow readers of one cached image hold one copy of it, not a thousand.
  std::shared_ptr<const std::string> sharedBody;
  bool close = false;  // close the connection after this response

  std::size_t bodySize() const { return sharedBody ? sharedBody->size() : body.size(); }

  void set(std::string name, std::string value);
  std::optional<std::string> header(std::string_view name) const;  // case-insensitive
};

// Lower-cases ASCII letters.
std::string lowerAscii(std::string_view text);

}  // namespace atelier::http
