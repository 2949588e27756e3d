#include "import_protocol.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

namespace atelier::engine::import {

namespace {

bool writeAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

ReadStatus readAll(int fd, char* data, std::size_t size,
                   std::chrono::steady_clock::time_point deadline) {
  while (size > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return ReadStatus::kTimeout;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1 << 30)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) return ReadStatus::kTimeout;
    const ssize_t n = ::read(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return ReadStatus::kClosed;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return ReadStatus::kOk;
}

}  // namespace

bool writeFrame(int fd, char kind, const std::string& payload) {
  const std::uint64_t size = payload.size();
  return writeAll(fd, &kind, 1) &&
         writeAll(fd, reinterpret_cast<const char*>(&size), sizeof size) &&
         writeAll(fd, payload.data(), payload.size());
}

ReadStatus readFrame(int fd, Frame& frame, std::chrono::steady_clock::time_point deadline,
                     std::size_t maxBytes) {
  char kind = 0;
  std::uint64_t size = 0;
  ReadStatus s = readAll(fd, &kind, 1, deadline);
  if (s == ReadStatus::kOk) s = readAll(fd, reinterpret_cast<char*>(&size), sizeof size, deadline);
  if (s != ReadStatus::kOk) return s;
  if (size > maxBytes) return ReadStatus::kTooLarge;
  frame.kind = kind;
  frame.payload.resize(static_cast<std::size_t>(size));
  return readAll(fd, frame.payload.data(), frame.payload.size(), deadline);
}

}  // namespace atelier::engine::import
