#include "exchange.hpp"

#include <future>
#include <sstream>

#include "atelier/http/error_response.hpp"
#include "beast_request.hpp"

namespace atelier::http {

namespace bhttp = boost::beast::http;

namespace {

std::string serialise(Response r, bool keep, const ServerLimits& limits, bool headOnly = false) {
  addResponseHeaders(r, limits);
  OutgoingResponse message = toBeast(std::move(r), keep);
  if (headOnly) message.message.body() = boost::beast::span<const char>();  // as the transport
  std::ostringstream out;
  out << message.message;
  return out.str();
}

// Puts `bytes` into the parser (consuming them) until `enough`, an error, or no progress.
template <typename Enough>
void feed(BeastParser& parser, std::string_view& bytes, boost::system::error_code& ec,
          Enough enough) {
  while (!ec && !enough(parser) && !bytes.empty()) {
    const std::size_t n = parser.put(boost::asio::buffer(bytes.data(), bytes.size()), ec);
    if (ec == bhttp::error::need_more) break;
    bytes.remove_prefix(n);
    if (n == 0 && !ec) break;
  }
}

}  // namespace

std::string exchange(std::string_view bytes, Application& app, const ServerLimits& limits,
                     std::chrono::milliseconds handlerTimeout) {
  std::string out;
  while (!bytes.empty()) {
    BeastParser parser;
    configureParser(parser, limits);
    parser.eager(false);
    boost::system::error_code ec;
    // The head first (put stops once it is complete), as the socket transport reads it.
    feed(parser, bytes, ec, [](const BeastParser& p) { return p.is_header_done(); });
    Request request;
    request.route = "rejected";
    std::optional<Response> early;
    if (ec && ec != bhttp::error::need_more) {
      early = responseForReadError(ec, limits, 0);
      if (!early) return out;
    } else if (!parser.is_header_done()) {
      return out;  // an incomplete head: a client that has not finished sending
    } else {
      early = admitHead(parser, app, limits, "", request);
    }
    if (early) {
      // As the transport does: the connection goes on only when no body is left unread.
      const bool goOn = parser.is_done() && parser.keep_alive() && !early->close;
      app.completed(request, *early, early->bodySize(), 0);
      out += serialise(std::move(*early), goOn, limits);
      if (!goOn) return out;
      continue;
    }
    parser.eager(true);
    feed(parser, bytes, ec, [](const BeastParser& p) { return p.is_done(); });
    if (ec && ec != bhttp::error::need_more) {
      early = responseForReadError(ec, limits, request.bodyLimit);
      if (early) out += serialise(std::move(*early), false, limits);
      return out;
    }
    if (!parser.is_done()) return out;  // the body has not all arrived
    const bool keep = parser.keep_alive();
    request.body = std::move(parser.get().body());
    auto promise = std::make_shared<std::promise<Response>>();
    auto once = std::make_shared<std::atomic<bool>>(false);
    std::future<Response> answer = promise->get_future();
    try {
      app.handle(request, [promise, once](Response r) {
        if (!once->exchange(true)) promise->set_value(std::move(r));
      });
    } catch (const std::exception& e) {
      if (!once->exchange(true))
        promise->set_value(
            errorResponse(500, "internal", std::string("internal error: ") + e.what()));
    }
    Response r = answer.wait_for(handlerTimeout) == std::future_status::ready
                     ? answer.get()
                     : errorResponse(504, "timeout", "the handler did not answer");
    const bool close = r.close || !keep;
    app.completed(request, r, r.bodySize(), 0);
    out += serialise(std::move(r), !close, limits, request.headOnly);
    if (close) return out;
  }
  return out;
}

}  // namespace atelier::http
