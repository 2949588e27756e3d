#pragma once
// HTTP at the byte level, for tests that send what no well-behaved client would: raw heads,
// slow bytes, pipelined requests, idle sockets.
#include <chrono>
#include <string>
#include <vector>

namespace atelier::test {

// A TCP connection to 127.0.0.1:port. Throws std::runtime_error when it cannot connect.
class RawConnection {
 public:
  // Connects to 127.0.0.1:port, from the loopback address `from` when given ("127.0.0.2":
  // another client, as the server sees it), with a receive buffer of `receiveBuffer` bytes
  // when given (a reader that takes little).
  explicit RawConnection(int port, const char* from = nullptr, int receiveBuffer = 0);
  ~RawConnection();
  RawConnection(RawConnection&& other) noexcept;
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  // Sends all bytes; false when the peer has closed (EPIPE/ECONNRESET).
  bool send(const std::string& bytes) const;
  // Reads what arrives until `until` returns true for the data so far, the peer closes, or
  // `timeout` passes.
  std::string receive(std::chrono::milliseconds timeout,
                      bool (*until)(const std::string&) = nullptr);
  // True when the peer has closed the connection (reads EOF or a reset within `timeout`).
  bool closedByPeer(std::chrono::milliseconds timeout);
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

struct RawResponse {
  int status = 0;
  std::string head;  // status line and headers
  std::string body;
};

// Splits a byte stream into the responses it holds (Content-Length framing).
std::vector<RawResponse> parseResponses(const std::string& bytes);

// True when `bytes` holds at least one complete response.
bool hasCompleteResponse(const std::string& bytes);

// "GET target HTTP/1.1" with a Host header: the request most tests send.
std::string getRequest(const std::string& target);

// One request on a fresh connection; the parsed response (status 0 when none came).
RawResponse rawRequest(int port, const std::string& bytes,
                       std::chrono::milliseconds timeout = std::chrono::seconds(30));

// The value of header `name` (case-insensitive) in a response head, empty when absent.
std::string headerOf(const RawResponse& r, const std::string& name);

}  // namespace atelier::test
