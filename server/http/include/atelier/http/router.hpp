#pragma once
// Routes by method and path template ("/api/v1/models/{id...}"): the template names the route
// in logs and metrics, so label values come only from this fixed set.
#include <functional>
#include <string>
#include <vector>

#include "atelier/http/message.hpp"

namespace atelier::http {

// Calls `respond` exactly once, from any thread, at any later time.
using Responder = std::function<void(Response)>;
using RouteHandler = std::function<void(Request&, Responder)>;

struct RouteOptions {
  std::size_t bodyLimit = 0;  // largest accepted body in bytes (0: no body)
  bool runInline = false;     // cheap and non-blocking: runs on the I/O thread
};

struct Route {
  std::string method;
  std::string pattern;  // "/api/v1/models/{id...}": {x} is one segment, {x...} the rest
  RouteHandler handler;
  RouteOptions options;
};

class Router {
 public:
  void add(std::string method, std::string pattern, RouteHandler handler, RouteOptions options);

  struct Match {
    const Route* route = nullptr;      // null: no route for this method and path
    int index = -1;                    // its position in routes()
    std::vector<std::string> params;   // the placeholders' values
    std::vector<std::string> allowed;  // methods of routes whose pattern matched the path
  };
  Match match(const std::string& method, const std::string& path) const;

  const std::vector<Route>& routes() const { return routes_; }

 private:
  static bool matches(const std::string& pattern, const std::string& path,
                      std::vector<std::string>& params);
  std::vector<Route> routes_;
};

}  // namespace atelier::http
