#pragma once
// What the transport serves: the application decides routes and limits once a head is read,
// runs the request, and hears of every response sent. All three must not throw (the transport
// also catches, and answers 500).
#include <optional>

#include "atelier/http/message.hpp"
#include "atelier/http/router.hpp"

namespace atelier::http {

class Application {
 public:
  virtual ~Application() = default;
  // Called once the head is read (the body is not). Sets request.route, request.bodyLimit and
  // request.runInline; returns a response to send at once without reading the body (401, 404,
  // 413, 503 ...), or nullopt to go on.
  virtual std::optional<Response> admit(Request& request) = 0;
  // Runs the request (its body read). `respond` must be called exactly once, from any thread;
  // `request` stays valid until then.
  virtual void handle(Request& request, Responder respond) = 0;
  // Every response written (its body moved out; `bytes` is its size), or refused by the
  // transport (route "rejected"): logs, metrics.
  virtual void completed(const Request& request, const Response& response, std::size_t bytes,
                         double ms) = 0;
};

}  // namespace atelier::http
