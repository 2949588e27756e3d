#include "target.hpp"

#include "atelier/core/hex_digit.hpp"
#include "atelier/http/http_error.hpp"
#include "atelier/http/utf8.hpp"

namespace atelier::http {

namespace {

// Decodes one component and checks it: UTF-8, no NUL.
std::string component(std::string_view raw, bool plusIsSpace, const std::string& field,
                      const char* what) {
  const auto decoded = percentDecode(raw, plusIsSpace);
  if (!decoded)
    throw HttpError(400, "bad_request", std::string("malformed percent-encoding in the ") + what,
                    field);
  if (decoded->find('\0') != std::string::npos)
    throw HttpError(400, "bad_request", std::string("the ") + what + " contains a NUL byte", field);
  if (!isValidUtf8(*decoded))
    throw HttpError(400, "invalid_utf8", std::string("the ") + what + " is not valid UTF-8", field);
  return *decoded;
}

}  // namespace

std::optional<std::string> percentDecode(std::string_view text, bool plusIsSpace) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '%') {
      if (i + 2 >= text.size()) return std::nullopt;
      const int hi = hexDigitValue(text[i + 1]), lo = hexDigitValue(text[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else if (c == '+' && plusIsSpace) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

Target parseTarget(std::string_view target) {
  if (target.empty() || target[0] != '/')
    throw HttpError(400, "bad_request", "the request target must be a path starting with '/'",
                    "path");
  Target t;
  const std::size_t q = target.find('?');
  const std::string_view rawPath = target.substr(0, q);
  std::string_view rawQuery = q == std::string_view::npos ? "" : target.substr(q + 1);
  const std::size_t hash = rawQuery.find('#');
  if (hash != std::string_view::npos) rawQuery = rawQuery.substr(0, hash);
  t.path = component(rawPath, false, "path", "path");
  while (!rawQuery.empty()) {
    const std::size_t amp = rawQuery.find('&');
    const std::string_view pair = rawQuery.substr(0, amp);
    rawQuery = amp == std::string_view::npos ? "" : rawQuery.substr(amp + 1);
    if (pair.empty()) continue;
    const std::size_t eq = pair.find('=');
    std::string name = component(pair.substr(0, eq), true, "query", "query parameter name");
    std::string value =
        eq == std::string_view::npos
            ? std::string()
            : component(pair.substr(eq + 1), true, "query." + name, "query parameter value");
    t.query.emplace_back(std::move(name), std::move(value));
  }
  return t;
}

}  // namespace atelier::http
