#pragma once
// The transport without a socket: request bytes in, response bytes out, through the same
// parser, checks and application calls as a connection (for fuzzing and tests).
#include <string>
#include <string_view>

#include "atelier/http/application.hpp"
#include "atelier/http/server_limits.hpp"

namespace atelier::http {

// Parses every (pipelined) request in `bytes`, answers each through `app` and returns the
// serialised responses in order. Stops after a response that closes the connection, or at
// bytes that do not complete a request. Handlers must answer within `handlerTimeout`
// (otherwise a 504 stands in).
std::string exchange(std::string_view bytes, Application& app, const ServerLimits& limits,
                     std::chrono::milliseconds handlerTimeout = std::chrono::seconds(10));

}  // namespace atelier::http
