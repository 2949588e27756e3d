#include "atelier/core/log_event.hpp"

#include <cstdio>

#include "atelier/core/utc_time.hpp"

namespace atelier {

void logLine(const nlohmann::json& line) {
  const std::string text =
      line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  // One fwrite of the whole line: lines of concurrent threads never interleave.
  std::fwrite(text.data(), 1, text.size(), stderr);
  std::fflush(stderr);
}

void logEvent(const char* level, const char* event, const std::string& message,
              const nlohmann::json& fields) {
  nlohmann::json line = {
      {"ts", utcNowIso(true)}, {"level", level}, {"event", event}, {"message", message}};
  if (fields.is_object())
    for (const auto& [key, value] : fields.items()) line[key] = value;
  logLine(line);
}

}  // namespace atelier
