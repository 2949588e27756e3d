#pragma once
// HTTP/1.1 over Boost.Beast: a few I/O threads hold every connection (an idle or slow client
// costs a socket and a buffer, never a thread), handlers that may block run on a separate
// pool, and every resource a client can hold is bounded (ServerLimits).
#include <atomic>
#include <memory>
#include <string>

#include "atelier/http/application.hpp"
#include "atelier/http/server_limits.hpp"

namespace atelier::http {

class HttpServer {
 public:
  HttpServer(Application& app, const ServerLimits& limits);
  ~HttpServer();  // stops and joins everything (use drain() first for a graceful stop)
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds and listens (port 0: any free port); returns the port. Throws Error(kIo).
  int bind(const std::string& host, int port);
  // Starts the I/O and handler threads; returns at once.
  void start();
  // Graceful stop: closes the listener and idle connections, lets requests in progress finish
  // (new requests on open connections get the application's answer, usually 503, then close)
  // until every connection is gone or `deadline` passes; then closes what is left. Returns the
  // number of connections closed by force.
  std::size_t drain(std::chrono::steady_clock::time_point deadline);
  // Stops the threads (after drain). Handlers still running are waited for.
  void stop();

  std::size_t openConnections() const;
  bool draining() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace atelier::http
