#pragma once
// The release, as `atelier --version` prints it and sidecars record it.

namespace atelier {

inline constexpr const char* kVersion = "0.1.0";

}  // namespace atelier
