#include "atelier/http/http_server.hpp"

#include "atelier/core/clock.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <sys/socket.h>

#include <cerrno>
#include <cstdio>
#include <mutex>
#include <thread>
#include <unordered_map>

#include "atelier/core/error.hpp"
#include "atelier/core/log_event.hpp"
#include "atelier/http/error_response.hpp"
#include "beast_request.hpp"
#include "request_id.hpp"

namespace atelier::http {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

// Beyond the connection cap with nothing idle to close: a canned answer, written without
// waiting (the socket buffer of a fresh connection takes it), then the socket is closed.
constexpr std::string_view kOverloaded =
    "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\n"
    "Cache-Control: no-store\r\nRetry-After: 1\r\nConnection: close\r\nContent-Length: 89\r\n\r\n"
    R"({"error":{"code":"overloaded","message":"too many open connections; retry in a second"}})"
    "\n";
static_assert(kOverloaded.size() - kOverloaded.find("\r\n\r\n") - 4 == 89);

}  // namespace

class Connection;

class HttpServer::Impl {
 public:
  Impl(Application& app, const ServerLimits& limits)
      : app_(app),
        limits_(limits),
        acceptor_(asio::make_strand(io_)),
        handlers_(limits.handlerThreads) {}

  Application& app_;
  const ServerLimits limits_;
  asio::io_context io_{limits_.ioThreads};
  // Keeps run() going while no socket operation is pending (every connection busy in a
  // handler, listener closed for a drain): answers still have to be written.
  asio::executor_work_guard<asio::io_context::executor_type> work_{io_.get_executor()};
  tcp::acceptor acceptor_;
  asio::thread_pool handlers_;
  std::vector<std::thread> ioThreads_;
  std::atomic<bool> draining_{false};
  std::atomic<bool> stopped_{false};
  std::atomic<std::size_t> bodyBytes_{0};  // of request bodies being read or handled

  // Response bodies being written, each buffer counted once however many connections write it
  // (a cached image shared by slow readers is one copy): ServerLimits::maxResponseMemory.
  std::mutex sendingMutex_;
  std::unordered_map<const std::string*, std::size_t> sending_;  // body -> writers
  std::size_t sendingBytes_ = 0;

  // Counts `body` among the responses being written; false (nothing counted) when a body not
  // already being written would pass the bound. Bodies under 64 KiB always fit (error
  // answers must get out).
  bool takeResponse(const std::string* body) {
    std::lock_guard lock(sendingMutex_);
    auto it = sending_.find(body);
    if (it != sending_.end()) {
      ++it->second;
      return true;
    }
    if (body->size() > (64u << 10) && sendingBytes_ + body->size() > limits_.maxResponseMemory)
      return false;
    sending_.emplace(body, 1);
    sendingBytes_ += body->size();
    return true;
  }
  void releaseResponse(const std::string* body) {
    std::lock_guard lock(sendingMutex_);
    auto it = sending_.find(body);
    if (it == sending_.end() || --it->second > 0) return;
    sendingBytes_ -= body->size();
    sending_.erase(it);
  }

  // Takes `bytes` of the body memory (ServerLimits::maxBodyMemory) if free.
  bool takeBodyBytes(std::size_t bytes) {
    std::size_t used = bodyBytes_.load();
    do {
      if (bytes > limits_.maxBodyMemory - std::min(used, limits_.maxBodyMemory)) return false;
    } while (!bodyBytes_.compare_exchange_weak(used, used + bytes));
    return true;
  }

  mutable std::mutex mutex_;
  std::unordered_map<std::uint64_t, std::weak_ptr<Connection>> connections_;
  std::uint64_t nextId_ = 1;

  void accept();
  void onAccept(beast::error_code ec, tcp::socket socket);
  std::uint64_t track(const std::shared_ptr<Connection>& c);
  void forget(std::uint64_t id);
  bool closeOldestIdle();
  void closeIdle();
  void closeAll();
  std::size_t open() const {
    std::lock_guard lock(mutex_);
    return connections_.size();
  }
};

// One client connection: reads a request (head, checks, body), dispatches it, writes the
// response, and repeats for keep-alive and pipelined requests, in order. Everything runs on
// the connection's strand; handlers on the pool answer by posting back to it.
// The client's address ("" when the socket has none any more).
std::string peerOf(const tcp::socket& socket) {
  beast::error_code ec;
  const tcp::endpoint remote = socket.remote_endpoint(ec);
  return ec ? std::string() : remote.address().to_string();
}

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  enum class State { kIdle, kReading, kBusy, kClosed };

  Connection(HttpServer::Impl& server, tcp::socket socket)
      : server_(server), peer_(peerOf(socket)), stream_(std::move(socket)) {}
  ~Connection() {
    releaseBody();
    releaseResponse();
  }

  void start(std::uint64_t id) {
    id_ = id;
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->waitForRequest(); });
  }

  State state() const { return state_.load(); }
  Clock::time_point idleSince() const { return idleSince_.load(); }

  // From any thread: closes the connection if it is (still) idle, or whatever its state.
  void closeFromOutside(bool onlyIfIdle) {
    asio::post(stream_.get_executor(), [self = shared_from_this(), onlyIfIdle] {
      if (!onlyIfIdle || self->state_ == State::kIdle) self->close();
    });
  }

 private:
  void waitForRequest() {
    if (server_.draining_) return close();
    if (buffer_.size() > 0) return readHead();  // a pipelined request is already here
    state_ = State::kIdle;
    idleSince_ = Clock::now();
    stream_.expires_after(server_.limits_.keepAlive);
    stream_.async_read_some(buffer_.prepare(4096),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              self->guard([&] {
                                self->buffer_.commit(n);
                                if (ec || n == 0) return self->close();
                                self->readHead();
                              });
                            });
  }

  void readHead() {
    state_ = State::kReading;
    started_ = Clock::now();
    parser_.emplace();
    configureParser(*parser_, server_.limits_);
    request_ = Request{};
    request_.route = "rejected";
    armReadTimer(server_.limits_.headTimeout);  // for the whole head, not per read
    bhttp::async_read_header(stream_, buffer_, *parser_,
                             [self = shared_from_this()](beast::error_code ec, std::size_t) {
                               self->guard([&] { self->onHead(ec); });
                             });
  }

  // The head and body deadlines are a timer of ours, not the stream's: the stream's timeout
  // closes the socket, and the 408 could never be sent. Ours cancels the read and answers.
  void armReadTimer(std::chrono::milliseconds limit) {
    stream_.expires_never();
    const std::uint64_t generation = ++readGeneration_;
    readTimedOut_ = false;
    readTimer_.expires_after(limit);
    readTimer_.async_wait([self = shared_from_this(), generation](beast::error_code ec) {
      if (ec || generation != self->readGeneration_) return;  // the read finished first
      self->readTimedOut_ = true;
      beast::error_code ignored;
      self->stream_.socket().cancel(ignored);
    });
  }
  void stopReadTimer() {
    ++readGeneration_;
    readTimer_.cancel();
  }

  void onHead(beast::error_code ec) {
    stopReadTimer();
    if (ec) return failRead(ec);
    keepAlive_ = parser_->keep_alive();
    http11_ = parser_->get().version() >= 11;
    if (std::optional<Response> early =
            admitHead(*parser_, server_.app_, server_.limits_, peer_, request_))
      return finishEarly(std::move(*early));
    if (parser_->is_done()) return dispatch();
    // A body larger than all the body memory can never be held.
    if (parser_->content_length() && *parser_->content_length() > server_.limits_.maxBodyMemory)
      return finishEarly(overloaded("request bodies in flight"));
    const auto expect = request_.header("expect");
    if (expect && lowerAscii(*expect) == "100-continue") {
      auto cont =
          std::make_shared<bhttp::response<bhttp::empty_body>>(bhttp::status::continue_, 11);
      stream_.expires_after(server_.limits_.writeTimeout);
      return bhttp::async_write(
          stream_, *cont, [self = shared_from_this(), cont](beast::error_code ec, std::size_t) {
            self->guard([&] {
              if (ec) return self->close();
              self->readBody();
            });
          });
    }
    readBody();
  }

  void readBody() {
    armReadTimer(server_.limits_.bodyTimeout);  // for the whole body
    readBodySome();
  }

  // The body is held in memory until answered, within the bound for all connections. It is
  // counted as it arrives, not as declared: idle bodies hold nothing, so they cannot lock
  // everyone else out.
  void readBodySome() {
    bhttp::async_read_some(stream_, buffer_, *parser_,
                           [self = shared_from_this()](beast::error_code ec, std::size_t) {
                             self->guard([&] {
                               if (ec) {
                                 self->stopReadTimer();
                                 return self->failRead(ec);
                               }
                               const std::size_t held = self->parser_->get().body().size();
                               if (held > self->bodyBytes_) {
                                 if (!self->server_.takeBodyBytes(held - self->bodyBytes_)) {
                                   self->stopReadTimer();
                                   return self->finishEarly(overloaded("request bodies in flight"));
                                 }
                                 self->bodyBytes_ = held;
                               }
                               if (!self->parser_->is_done()) return self->readBodySome();
                               self->stopReadTimer();
                               self->dispatch();
                             });
                           });
  }

  // A 503 for a bound of memory that is full now and frees itself soon.
  static Response overloaded(const std::string& what) {
    Response busy = errorResponse(503, "overloaded", "too many " + what + "; retry in a second");
    busy.set("Retry-After", "1");
    return busy;
  }

  void failRead(beast::error_code ec) {
    if (readTimedOut_) ec = beast::error::timeout;  // our timer cancelled the read
    std::optional<Response> r = responseForReadError(ec, server_.limits_, request_.bodyLimit);
    if (!r) return close();
    finishEarly(std::move(*r));
  }

  // A response before (or instead of) reading the body: when a body is still unread, the
  // connection closes after it, since what follows on the wire is the rest of this request.
  void finishEarly(Response r) {
    if (!parser_ || !parser_->is_done()) r.close = true;  // (a GET without a body can go on)
    send(std::move(r));
  }

  void dispatch() {
    state_ = State::kBusy;
    request_.body = std::move(parser_->get().body());
    parser_.reset();
    request_.clientGone = std::make_shared<std::atomic<bool>>(false);
    request_.received = Clock::now();
    watchForDisconnect(request_.clientGone);
    auto once = std::make_shared<std::atomic<bool>>(false);
    Responder respond = [self = shared_from_this(), once](Response r) {
      if (once->exchange(true)) return;
      asio::post(self->stream_.get_executor(), [self, r = std::move(r)]() mutable {
        self->guard([&] { self->send(std::move(r)); });
      });
    };
    const auto run = [self = shared_from_this(), respond] {
      try {
        self->server_.app_.handle(self->request_, respond);
      } catch (const std::exception& e) {
        respond(errorResponse(500, "internal", std::string("internal error: ") + e.what()));
      } catch (...) {
        respond(errorResponse(500, "internal", "internal error"));
      }
    };
    if (request_.runInline)
      run();
    else
      asio::post(server_.handlers_, run);
  }

  // While the request is handled, a readable socket is either the client's next (pipelined)
  // request or its goodbye: a peek that fails marks the request's client gone. A peek that
  // reads 0 bytes is an end of input, which may be a half-close (the client still reads): an
  // HTTP/1.1 client is sent an interim 100 (Continue), which every HTTP/1.1 client reads past
  // (RFC 9110 section 15.2), and is gone only when its host answers that with a reset.
  void watchForDisconnect(const std::shared_ptr<std::atomic<bool>>& gone) {
    if (buffer_.size() > 0) return;  // a pipelined request is already read: the client is there
    stream_.socket().async_wait(tcp::socket::wait_read, [self = shared_from_this(),
                                                         gone](beast::error_code ec) {
      if (ec || self->state_ != State::kBusy) return;
      char byte = 0;
      const int fd = self->stream_.socket().native_handle();
      const ssize_t n = ::recv(fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT);
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
        return gone->store(true);
      if (n != 0) return;
      if (!self->http11_) return gone->store(true);  // HTTP/1.0: no interim answers
      static constexpr char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
      const ssize_t sent = ::send(fd, kContinue, sizeof kContinue - 1, MSG_DONTWAIT | MSG_NOSIGNAL);
      if (sent != static_cast<ssize_t>(sizeof kContinue - 1)) return gone->store(true);
      self->checkDeparture(gone, std::chrono::milliseconds(20));
    });
  }

  // After the probe: a reset means the client closed its socket; none, that it only stopped
  // sending. Checked until the request is answered.
  void checkDeparture(const std::shared_ptr<std::atomic<bool>>& gone,
                      std::chrono::milliseconds delay) {
    departureTimer_.expires_after(delay);
    departureTimer_.async_wait([self = shared_from_this(), gone](beast::error_code ec) {
      if (ec || self->state_ != State::kBusy) return;
      const int fd = self->stream_.socket().native_handle();
      int err = 0;
      socklen_t len = sizeof err;
      getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      char byte = 0;
      const ssize_t n = ::recv(fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT);
      if (err != 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR))
        return gone->store(true);
      self->checkDeparture(gone, std::chrono::milliseconds(250));
    });
  }

  void send(Response r) {
    releaseBody();  // answered: the handler is done with the body
    if (state_ == State::kClosed) return;
    state_ = State::kBusy;
    const bool keep = keepAlive_ && !r.close && !server_.draining_;
    addResponseHeaders(r, server_.limits_);
    if (request_.requestId.empty()) request_.requestId = newRequestId();  // before its head
    r.set("X-Request-Id", request_.requestId);
    sent_ = Response{};  // what the log needs, without the body
    sent_.status = r.status;
    sent_.headers = r.headers;
    sent_.contentType = r.contentType;
    auto out = std::make_shared<OutgoingResponse>(toBeast(std::move(r), keep));
    if (request_.headOnly) {  // the GET's headers, its Content-Length included; no body
      out->message.body() = beast::span<const char>();
      out->body = std::make_shared<const std::string>();
    }
    if (!server_.takeResponse(out->body.get())) {
      Response busy = overloaded("responses are being sent");
      addResponseHeaders(busy, server_.limits_);
      busy.set("X-Request-Id", request_.requestId);
      sent_.status = busy.status;
      out = std::make_shared<OutgoingResponse>(toBeast(std::move(busy), keep));
      server_.takeResponse(out->body.get());  // small: always fits
    }
    response_ = std::move(out);
    bytes_ = response_->body->size();
    serializer_.emplace(response_->message);
    writeDeadline_ = Clock::now() + server_.limits_.writeTimeout;  // for the whole response
    writeSome(keep);
  }

  // A reader that takes no byte for writeStall, or not all of the response by writeTimeout, is
  // cut: a client that never reads holds a connection for seconds, not for ever.
  void writeSome(bool keep) {
    stream_.expires_at(std::min(writeDeadline_, Clock::now() + server_.limits_.writeStall));
    bhttp::async_write_some(stream_, *serializer_,
                            [self = shared_from_this(), keep](beast::error_code ec, std::size_t) {
                              self->guard([&] {
                                if (!ec && !self->serializer_->is_done())
                                  return self->writeSome(keep);
                                self->completed();
                                self->releaseResponse();
                                if (ec) return self->close();
                                if (!keep) return self->lingerClose();
                                self->waitForRequest();
                              });
                            });
  }

  void releaseResponse() {
    serializer_.reset();
    if (response_) server_.releaseResponse(response_->body.get());
    response_.reset();
  }

  void completed() {
    try {
      server_.app_.completed(request_, sent_, bytes_, msSince(started_));
    } catch (...) {
      // A log line or a metric must never take a connection down.
    }
  }

  // Half-closes, then reads and drops what the client still sends (briefly): closing a socket
  // with unread data sends a reset, which can destroy the response before the client reads it.
  void lingerClose() {
    state_ = State::kReading;
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    if (ec) return close();
    lingerUntil_ = Clock::now() + std::chrono::seconds(2);
    drainInput();
  }

  void drainInput() {
    if (Clock::now() >= lingerUntil_) return close();
    stream_.expires_at(lingerUntil_);
    buffer_.clear();
    stream_.async_read_some(buffer_.prepare(65536),
                            [self = shared_from_this()](beast::error_code ec, std::size_t) {
                              self->guard([&] {
                                if (ec) return self->close();
                                self->drainInput();
                              });
                            });
  }

  void close() {
    if (state_.exchange(State::kClosed) == State::kClosed) return;
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.close();
    server_.forget(id_);
  }

  // No exception leaves a completion handler: the connection is closed instead.
  template <typename F>
  void guard(F&& f) {
    try {
      f();
    } catch (...) {
      close();
    }
  }

  void releaseBody() {
    server_.bodyBytes_ -= bodyBytes_;
    bodyBytes_ = 0;
  }

  HttpServer::Impl& server_;
  std::string peer_;           // the client's address
  std::size_t bodyBytes_ = 0;  // taken from the server's body memory for this request
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_{server_.limits_.maxHeadBytes + 4096};
  std::optional<BeastParser> parser_;
  Request request_;
  Response sent_;
  std::size_t bytes_ = 0;
  std::shared_ptr<OutgoingResponse> response_;
  std::optional<bhttp::response_serializer<bhttp::span_body<const char>>> serializer_;
  Clock::time_point writeDeadline_;
  asio::steady_timer readTimer_{stream_.get_executor()};
  asio::steady_timer departureTimer_{stream_.get_executor()};
  bool http11_ = true;
  std::uint64_t readGeneration_ = 0;
  bool readTimedOut_ = false;
  bool keepAlive_ = true;
  std::uint64_t id_ = 0;
  Clock::time_point started_ = Clock::now();
  Clock::time_point lingerUntil_;
  std::atomic<State> state_{State::kIdle};
  std::atomic<Clock::time_point> idleSince_{Clock::now()};
};

void HttpServer::Impl::accept() {
  acceptor_.async_accept(asio::make_strand(io_), [this](beast::error_code ec, tcp::socket s) {
    onAccept(ec, std::move(s));
  });
}

void HttpServer::Impl::onAccept(beast::error_code ec, tcp::socket socket) {
  if (ec == asio::error::operation_aborted || !acceptor_.is_open()) return;
  try {
    if (!ec) {
      beast::error_code ignored;
      socket.set_option(tcp::no_delay(true), ignored);  // no 40 ms delayed-ACK stall
      if (open() >= limits_.maxConnections && !closeOldestIdle()) {
        socket.non_blocking(true, ignored);
        socket.write_some(asio::buffer(kOverloaded.data(), kOverloaded.size()), ignored);
        socket.shutdown(tcp::socket::shutdown_both, ignored);
        socket.close(ignored);
      } else {
        auto c = std::make_shared<Connection>(*this, std::move(socket));
        c->start(track(c));
      }
    } else if (ec == asio::error::no_descriptors) {
      // Out of file descriptors: back off briefly instead of spinning on accept.
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  } catch (...) {
    // A failed accept loses that one connection, never the listener.
  }
  accept();
}

std::uint64_t HttpServer::Impl::track(const std::shared_ptr<Connection>& c) {
  std::lock_guard lock(mutex_);
  const std::uint64_t id = nextId_++;
  connections_[id] = c;
  return id;
}

void HttpServer::Impl::forget(std::uint64_t id) {
  std::lock_guard lock(mutex_);
  connections_.erase(id);
}

bool HttpServer::Impl::closeOldestIdle() {
  std::shared_ptr<Connection> oldest;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, weak] : connections_) {
      auto c = weak.lock();
      if (c && c->state() == Connection::State::kIdle &&
          (!oldest || c->idleSince() < oldest->idleSince()))
        oldest = c;
    }
  }
  if (!oldest) return false;
  oldest->closeFromOutside(true);
  return true;
}

void HttpServer::Impl::closeIdle() {
  std::lock_guard lock(mutex_);
  for (const auto& [id, weak] : connections_)
    if (auto c = weak.lock()) c->closeFromOutside(true);
}

void HttpServer::Impl::closeAll() {
  std::lock_guard lock(mutex_);
  for (const auto& [id, weak] : connections_)
    if (auto c = weak.lock()) c->closeFromOutside(false);
}

HttpServer::HttpServer(Application& app, const ServerLimits& limits)
    : impl_(std::make_unique<Impl>(app, limits)) {}

HttpServer::~HttpServer() {
  stop();
}

int HttpServer::bind(const std::string& host, int port) {
  try {
    const auto address = asio::ip::make_address(host == "localhost" ? "127.0.0.1" : host);
    tcp::endpoint endpoint(address, static_cast<unsigned short>(port));
    impl_->acceptor_.open(endpoint.protocol());
    impl_->acceptor_.set_option(asio::socket_base::reuse_address(true));
    impl_->acceptor_.bind(endpoint);
    impl_->acceptor_.listen(asio::socket_base::max_listen_connections);
    return impl_->acceptor_.local_endpoint().port();
  } catch (const std::exception& e) {
    throw Error(ErrorCode::kIo,
                "cannot listen on " + host + ":" + std::to_string(port) + " (" + e.what() + ")");
  }
}

void HttpServer::start() {
  impl_->accept();
  for (int i = 0; i < std::max(1, impl_->limits_.ioThreads); ++i)
    impl_->ioThreads_.emplace_back([this] {
      for (;;) {
        try {
          impl_->io_.run();
          return;
        } catch (const std::exception& e) {
          logEvent("error", "io_thread", std::string("I/O thread: ") + e.what());
        } catch (...) {
          logEvent("error", "io_thread", "I/O thread: unknown exception");
        }
      }
    });
}

std::size_t HttpServer::drain(Clock::time_point deadline) {
  impl_->draining_ = true;
  asio::post(impl_->acceptor_.get_executor(), [this] {
    beast::error_code ec;
    impl_->acceptor_.close(ec);
  });
  impl_->closeIdle();
  while (impl_->open() > 0 && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::size_t left = impl_->open();
  if (left > 0) {
    impl_->closeAll();
    const auto until = Clock::now() + std::chrono::seconds(1);
    while (impl_->open() > 0 && Clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return left;
}

void HttpServer::stop() {
  if (impl_->stopped_.exchange(true)) return;
  impl_->draining_ = true;
  impl_->io_.stop();
  for (std::thread& t : impl_->ioThreads_)
    if (t.joinable()) t.join();
  impl_->handlers_.join();
}

std::size_t HttpServer::openConnections() const {
  return impl_->open();
}

bool HttpServer::draining() const {
  return impl_->draining_;
}

}  // namespace atelier::http
