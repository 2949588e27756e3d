// multipart/form-data: the content type's boundary and the body's parts.
#include <cstdint>
#include <string>

#include "atelier/http/http_error.hpp"
#include "atelier/http/multipart.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The first line is the Content-Type, the rest the body.
  const std::size_t eol = text.find('\n');
  const std::string type = text.substr(0, eol);
  const std::string body = eol == std::string::npos ? "" : text.substr(eol + 1);
  try {
    const auto boundary = atelier::http::multipartBoundary(type);
    const auto parts = atelier::http::parseMultipart(body, boundary.value_or("B"));
    for (const auto& p : parts)
      if (p.content.data() < body.data() ||
          p.content.data() + p.content.size() > body.data() + body.size())
        __builtin_trap();  // a part must lie inside the body
  } catch (const atelier::http::HttpError&) {
  }
  return 0;
}
