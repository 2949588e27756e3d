#pragma once
// The request target ("/api/v1/render?model=knot.obj&p.bands=0.3,0.7") to a decoded path and
// query, refusing what no handler should ever see.
#include <string>
#include <string_view>

#include "atelier/http/message.hpp"

namespace atelier::http {

struct Target {
  std::string path;  // percent-decoded
  Fields query;      // percent-decoded, '+' as space, in order
};

// Decodes an origin-form target. Throws HttpError(400) naming the part at fault ("path",
// "query", "query.NAME") for a target that does not start with '/', a malformed %XX, a NUL
// byte, or bytes that are not UTF-8 once decoded.
Target parseTarget(std::string_view target);

// Decodes %XX (and '+' as space when `plusIsSpace`); nullopt for a malformed escape.
std::optional<std::string> percentDecode(std::string_view text, bool plusIsSpace);

}  // namespace atelier::http
