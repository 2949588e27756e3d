#pragma once
// X-Request-Id: the id a request is logged and answered under, so that one request can be
// followed through balancers, this server's log and the client's.
#include <optional>
#include <string>

namespace atelier::http {

// The client's (or a balancer's) id when it is 1-128 of [A-Za-z0-9._:-] (anything else could
// forge log lines or headers), else a new one.
std::string requestIdFor(const std::optional<std::string>& header);

// 32 random hex digits.
std::string newRequestId();

}  // namespace atelier::http
