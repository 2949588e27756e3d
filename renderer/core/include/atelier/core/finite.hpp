#pragma once
// Whether numbers from a file or a request are usable: no NaN, no infinity.
#include <cmath>

#include <glm/glm.hpp>

namespace atelier {

inline bool finite(double v) {
  return std::isfinite(v);
}

// Every component finite.
template <glm::length_t N, typename T, glm::qualifier Q>
bool finite(const glm::vec<N, T, Q>& v) {
  for (glm::length_t i = 0; i < N; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

}  // namespace atelier
