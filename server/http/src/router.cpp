#include "atelier/http/router.hpp"

#include <algorithm>

namespace atelier::http {

void Router::add(std::string method, std::string pattern, RouteHandler handler,
                 RouteOptions options) {
  routes_.push_back({std::move(method), std::move(pattern), std::move(handler), options});
}

bool Router::matches(const std::string& pattern, const std::string& path,
                     std::vector<std::string>& params) {
  params.clear();
  std::size_t p = 0, s = 0;
  while (p < pattern.size()) {
    if (pattern[p] != '{') {
      if (s >= path.size() || path[s] != pattern[p]) return false;
      ++p, ++s;
      continue;
    }
    const std::size_t close = pattern.find('}', p);
    const bool rest = pattern.compare(close - 3, 3, "...") == 0;
    const std::size_t end = rest ? path.size() : std::min(path.find('/', s), path.size());
    if (end == s) return false;  // placeholders match at least one character
    params.push_back(path.substr(s, end - s));
    s = end;
    p = close + 1;
  }
  return s == path.size();
}

Router::Match Router::match(const std::string& method, const std::string& path) const {
  Match m;
  std::vector<std::string> params;
  for (const Route& r : routes_) {
    if (!matches(r.pattern, path, params)) continue;
    if (r.method == method) {
      m.route = &r;
      m.index = static_cast<int>(&r - routes_.data());
      m.params = params;
      return m;
    }
    if (std::find(m.allowed.begin(), m.allowed.end(), r.method) == m.allowed.end())
      m.allowed.push_back(r.method);
  }
  return m;
}

}  // namespace atelier::http
