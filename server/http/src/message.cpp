#include "atelier/http/message.hpp"

#include <algorithm>

namespace atelier::http {

std::string lowerAscii(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

namespace {

std::optional<std::string> find(const Fields& fields, std::string_view name, bool anyCase) {
  for (const auto& [k, v] : fields)
    if (anyCase ? lowerAscii(k) == lowerAscii(name) : k == name) return v;
  return std::nullopt;
}

}  // namespace

std::optional<std::string> Request::header(std::string_view name) const {
  return find(headers, name, false);
}

std::optional<std::string> Request::param(std::string_view name) const {
  return find(query, name, false);
}

void Response::set(std::string name, std::string value) {
  const std::string key = lowerAscii(name);
  for (auto& [k, v] : headers)
    if (lowerAscii(k) == key) {
      v = std::move(value);
      return;
    }
  headers.emplace_back(std::move(name), std::move(value));
}

std::optional<std::string> Response::header(std::string_view name) const {
  return find(headers, name, true);
}

}  // namespace atelier::http
