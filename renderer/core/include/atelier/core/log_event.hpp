#pragma once
// The server's lifecycle and error lines: one JSON object a line on stderr, the stream the
// request log uses, so that one log pipeline reads both.
#include <string>

#include <nlohmann/json.hpp>

namespace atelier {

// Writes {"ts": ISO 8601 with milliseconds, "level", "event", "message", ...fields} and a
// newline to stderr in one write. `fields` must be an object (or null); strings that are not
// valid UTF-8 are written with U+FFFD, never an exception.
void logEvent(const char* level, const char* event, const std::string& message,
              const nlohmann::json& fields = nullptr);

// Writes an already-built line (the request log's) the same way.
void logLine(const nlohmann::json& line);

}  // namespace atelier
