#pragma once
// UTF-8 validity, for every byte a client sends before it reaches a log line or a JSON document.
#include <string>
#include <string_view>

namespace atelier::http {

// True when `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing
// past U+10FFFF). NUL bytes are valid UTF-8; callers that cannot take them check separately.
bool isValidUtf8(std::string_view text);

// `text` with every ill-formed byte replaced by U+FFFD and control characters below 0x20 as
// '?': safe to embed in a message, a log line or a JSON string. Truncated to `maxBytes`.
std::string printable(std::string_view text, std::size_t maxBytes = 200);

}  // namespace atelier::http
