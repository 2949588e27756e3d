#include "request_id.hpp"

#include <random>

namespace atelier::http {

std::string newRequestId() {
  thread_local std::mt19937_64 random{std::random_device{}()};
  static const char* hex = "0123456789abcdef";
  std::string id(32, '0');
  for (std::size_t half = 0; half < 2; ++half) {
    std::uint64_t bits = random();
    for (std::size_t i = 0; i < 16; ++i, bits >>= 4) id[half * 16 + i] = hex[bits & 15];
  }
  return id;
}

std::string requestIdFor(const std::optional<std::string>& header) {
  if (!header || header->empty() || header->size() > 128) return newRequestId();
  for (const char c : *header)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
          c == '_' || c == ':' || c == '-'))
      return newRequestId();
  return *header;
}

}  // namespace atelier::http
