#pragma once
// Beast's parsed request head to Request, with the checks every request gets before any
// handler sees it. Shared by the socket transport and the in-memory exchange (fuzzing).
#include <boost/beast/http.hpp>

#include "atelier/http/application.hpp"
#include "atelier/http/message.hpp"
#include "atelier/http/server_limits.hpp"

namespace atelier::http {

using BeastParser = boost::beast::http::request_parser<boost::beast::http::string_body>;

// A parser configured with the limits (head size; the body limit is set per route later).
void configureParser(BeastParser& parser, const ServerLimits& limits);

// Method, target, path, query and headers of a complete head. Throws HttpError: 431 for more
// than limits.maxHeaders fields, 400 for a bad target (parseTarget) or a header value that is
// not UTF-8 (field "header.NAME").
Request requestFromHead(const BeastParser& parser, const ServerLimits& limits);

// Everything between a complete head and its body: requestFromHead, the application's
// admit, the declared body length against the route's limit (413 before reading it), then the
// parser's body limit for chunked bodies. Fills `request`, its client from `peer` (the TCP
// peer's address) by limits.trustedProxies; returns a response to send instead.
std::optional<Response> admitHead(BeastParser& parser, Application& app, const ServerLimits& limits,
                                  const std::string& peer, Request& request);

// The status and JSON error for a Beast read error (431 head too large, 413 body too large,
// 408 timeout, 400 malformed), or nullopt when the peer simply went away.
std::optional<Response> responseForReadError(const boost::system::error_code& ec,
                                             const ServerLimits& limits, std::size_t bodyLimit);

// Sets limits.responseHeaders (X-Atelier-Instance) on a response about to be sent.
void addResponseHeaders(Response& response, const ServerLimits& limits);

// A response on its way out: Beast's message refers to `body` (shared, never copied), which
// lives as long as this does.
struct OutgoingResponse {
  std::shared_ptr<const std::string> body;
  boost::beast::http::response<boost::beast::http::span_body<const char>> message;
};

// Response -> Beast's message (Content-Type, Content-Length, keep-alive as given); the body is
// the response's sharedBody, or its own bytes moved into a shared string.
OutgoingResponse toBeast(Response response, bool keepAlive);

}  // namespace atelier::http
