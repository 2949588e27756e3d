#pragma once
// The wall-clock time as logs, events and sidecars write it.
#include <string>

namespace atelier {

// Now in UTC, ISO 8601: 2026-12-20T00:21:07Z, or with `milliseconds` 2026-12-20T00:21:07.123Z.
std::string utcNowIso(bool milliseconds = false);

}  // namespace atelier
