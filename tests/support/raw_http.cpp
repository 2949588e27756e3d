#include "raw_http.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <stdexcept>

namespace atelier::test {

RawConnection::RawConnection(int port, const char* from, int receiveBuffer) {
  fd_ = socket(AF_INET, SOCK_STREAM, 0);
  if (fd_ >= 0 && receiveBuffer > 0)  // before connect: the window it advertises stays small
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receiveBuffer, sizeof receiveBuffer);
  if (fd_ >= 0 && from) {
    sockaddr_in local{};
    local.sin_family = AF_INET;
    inet_pton(AF_INET, from, &local.sin_addr);
    if (bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) {
      ::close(fd_);
      throw std::runtime_error(std::string("cannot bind to ") + from);
    }
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd_ < 0 || connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    if (fd_ >= 0) ::close(fd_);
    throw std::runtime_error("cannot connect to port " + std::to_string(port));
  }
}

RawConnection::~RawConnection() {
  if (fd_ >= 0) ::close(fd_);
}

RawConnection::RawConnection(RawConnection&& other) noexcept : fd_(other.fd_) {
  other.fd_ = -1;
}

bool RawConnection::send(const std::string& bytes) const {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string RawConnection::receive(std::chrono::milliseconds timeout,
                                   bool (*until)(const std::string&)) {
  std::string data;
  const auto end = std::chrono::steady_clock::now() + timeout;
  char buf[65536];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) break;
    data.append(buf, static_cast<std::size_t>(n));
    if (until && until(data)) break;
  }
  return data;
}

bool RawConnection::closedByPeer(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  char buf[4096];
  for (;;) {  // polls at least once, so a timeout of 0 asks "has it closed by now?"
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(std::max<long long>(0, left.count()))) <= 0) return false;
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) return true;
  }
}

std::vector<RawResponse> parseResponses(const std::string& bytes) {
  std::vector<RawResponse> out;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const std::size_t headEnd = bytes.find("\r\n\r\n", pos);
    if (headEnd == std::string::npos) break;
    RawResponse r;
    r.head = bytes.substr(pos, headEnd - pos);
    if (r.head.rfind("HTTP/1.1 ", 0) != 0) break;
    r.status = std::atoi(r.head.c_str() + 9);
    const std::string length = headerOf(r, "content-length");
    const std::size_t n = length.empty() ? 0 : std::stoul(length);
    if (headEnd + 4 + n > bytes.size()) break;
    r.body = bytes.substr(headEnd + 4, n);
    pos = headEnd + 4 + n;
    out.push_back(std::move(r));
  }
  return out;
}

bool hasCompleteResponse(const std::string& bytes) {
  return !parseResponses(bytes).empty();
}

std::string getRequest(const std::string& target) {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
}

RawResponse rawRequest(int port, const std::string& bytes, std::chrono::milliseconds timeout) {
  RawConnection c(port);
  c.send(bytes);
  const auto responses = parseResponses(c.receive(timeout, hasCompleteResponse));
  return responses.empty() ? RawResponse{} : responses.front();
}

std::string headerOf(const RawResponse& r, const std::string& name) {
  const auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  const std::string head = lower(r.head), key = "\r\n" + lower(name) + ":";
  const std::size_t at = head.find(key);
  if (at == std::string::npos) return {};
  std::size_t start = at + key.size();
  const std::size_t end = r.head.find("\r\n", start);
  while (start < r.head.size() && r.head[start] == ' ') ++start;
  return r.head.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

}  // namespace atelier::test
