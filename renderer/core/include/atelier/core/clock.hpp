#pragma once
// Milliseconds on the steady clock: how every timing (Server-Timing, logs, --timings) is taken.
#include <chrono>

namespace atelier {

// Milliseconds from `a` to `b`.
inline double msBetween(std::chrono::steady_clock::time_point a,
                        std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Milliseconds since `start`.
inline double msSince(std::chrono::steady_clock::time_point start) {
  return msBetween(start, std::chrono::steady_clock::now());
}

}  // namespace atelier
