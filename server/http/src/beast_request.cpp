#include "beast_request.hpp"

#include "request_id.hpp"

#include <boost/asio/error.hpp>
#include <boost/beast/core/error.hpp>

#include "atelier/http/client_address.hpp"
#include "atelier/http/error_response.hpp"
#include "atelier/http/http_error.hpp"
#include "atelier/http/utf8.hpp"
#include "target.hpp"

namespace atelier::http {

namespace bhttp = boost::beast::http;

void configureParser(BeastParser& parser, const ServerLimits& limits) {
  parser.header_limit(static_cast<std::uint32_t>(limits.maxHeadBytes));
  // No limit while the head is read (Beast would check Content-Length against it there);
  // admitHead sets the route's limit before any body byte is read.
  parser.body_limit(boost::none);
}

Request requestFromHead(const BeastParser& parser, const ServerLimits& limits) {
  const auto& head = parser.get();
  std::size_t count = 0;
  for (auto it = head.begin(); it != head.end(); ++it) ++count;
  if (count > limits.maxHeaders)
    throw HttpError(431, "too_large",
                    "more than " + std::to_string(limits.maxHeaders) + " header fields");
  // Framing (RFC 9112): a Transfer-Encoding whose final coding is not chunked gives the body
  // no length a server can trust, and on HTTP/1.0 none at all: 400 and the connection closes
  // (the parser would otherwise read the body as the next request). HTTP/1.1 needs exactly
  // one Host.
  std::size_t hosts = 0;
  for (const auto& field : head) {
    if (lowerAscii(field.name_string()) == "host") ++hosts;
    if (lowerAscii(field.name_string()) != "transfer-encoding") continue;
    if (head.version() < 11)
      throw HttpError(400, "bad_request", "Transfer-Encoding is not allowed in HTTP/1.0",
                      "header.transfer-encoding");
    std::string codings = lowerAscii(field.value());
    while (!codings.empty() && (codings.back() == ' ' || codings.back() == '\t'))
      codings.pop_back();
    const std::size_t comma = codings.rfind(',');
    std::string last = comma == std::string::npos ? codings : codings.substr(comma + 1);
    while (!last.empty() && (last.front() == ' ' || last.front() == '\t')) last.erase(0, 1);
    if (last != "chunked")
      throw HttpError(400, "bad_request",
                      "Transfer-Encoding must end with chunked (the only coding this server reads)",
                      "header.transfer-encoding");
  }
  if (head.version() >= 11 && hosts != 1)
    throw HttpError(400, "bad_request",
                    hosts == 0 ? "an HTTP/1.1 request needs a Host header"
                               : "a request may have only one Host header",
                    "header.host");
  Request r;
  r.method = std::string(head.method_string());
  r.target = std::string(head.target());
  Target t = parseTarget(r.target);
  r.path = std::move(t.path);
  r.query = std::move(t.query);
  for (const auto& field : head) {
    std::string name = lowerAscii(field.name_string());
    std::string value(field.value());
    if (!isValidUtf8(value))
      throw HttpError(400, "invalid_utf8", "the " + name + " header is not valid UTF-8",
                      "header." + name);
    r.headers.emplace_back(std::move(name), std::move(value));
  }
  r.requestId = requestIdFor(r.header("x-request-id"));
  return r;
}

std::optional<Response> admitHead(BeastParser& parser, Application& app, const ServerLimits& limits,
                                  const std::string& peer, Request& request) {
  try {
    request = requestFromHead(parser, limits);
    request.route = "unmatched";
    request.peer =
        clientAddress(peer, request.headers, limits.trustedProxies, limits.forwardedHeader);
  } catch (const HttpError& e) {
    request.method = std::string(parser.get().method_string());  // for the log line
    request.target = std::string(parser.get().target());
    request.peer = peer;
    Response r = errorResponse(e);
    r.close = true;  // a head this wrong says nothing trustworthy about what follows it
    return r;
  }
  if (std::optional<Response> early = app.admit(request)) return early;
  const auto declared = parser.content_length();
  if (declared && *declared > request.bodyLimit)
    return errorResponse(413, "too_large",
                         "the request body (" + std::to_string(*declared) + " bytes) exceeds " +
                             std::to_string(request.bodyLimit) + " bytes for " + request.method +
                             " " + request.route,
                         "body");
  parser.body_limit(request.bodyLimit);
  return std::nullopt;
}

std::optional<Response> responseForReadError(const boost::system::error_code& ec,
                                             const ServerLimits& limits, std::size_t bodyLimit) {
  if (ec == bhttp::error::end_of_stream || ec == boost::asio::error::eof ||
      ec == boost::asio::error::connection_reset || ec == boost::asio::error::operation_aborted ||
      ec == boost::asio::error::broken_pipe || ec == bhttp::error::partial_message)
    return std::nullopt;
  if (ec == boost::beast::error::timeout)
    return errorResponse(408, "timeout",
                         "the request did not arrive in time (head within " +
                             std::to_string(limits.headTimeout.count()) + " ms, body within " +
                             std::to_string(limits.bodyTimeout.count()) + " ms)");
  if (ec == bhttp::error::header_limit)
    return errorResponse(
        431, "too_large",
        "the request head exceeds " + std::to_string(limits.maxHeadBytes >> 10) + " KiB");
  if (ec == bhttp::error::body_limit)
    return errorResponse(
        413, "too_large",
        "the request body exceeds " + std::to_string(bodyLimit) + " bytes for this route", "body");
  return errorResponse(400, "bad_request", "malformed HTTP request (" + ec.message() + ")");
}

void addResponseHeaders(Response& response, const ServerLimits& limits) {
  for (const auto& [name, value] : limits.responseHeaders) response.set(name, value);
}

OutgoingResponse toBeast(Response response, bool keepAlive) {
  OutgoingResponse out;
  out.body = response.sharedBody ? std::move(response.sharedBody)
                                 : std::make_shared<const std::string>(std::move(response.body));
  auto& res = out.message;
  res.version(11);
  res.result(static_cast<unsigned>(response.status));
  for (auto& [name, value] : response.headers) res.set(name, value);
  if (!response.contentType.empty()) res.set(bhttp::field::content_type, response.contentType);
  res.body() = boost::beast::span<const char>(out.body->data(), out.body->size());
  res.keep_alive(keepAlive);
  if (response.status == 304 || response.status == 204)
    res.content_length(boost::none);
  else
    res.prepare_payload();
  return out;
}

}  // namespace atelier::http
