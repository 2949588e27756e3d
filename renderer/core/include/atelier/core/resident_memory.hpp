#pragma once
// How much memory this process holds: what the render pool's context recycling, /metrics and
// /api/v1/health report.
#include <cstddef>

namespace atelier {

// This process's resident memory (/proc/self/statm), 0 where unknown.
std::size_t residentBytes();

}  // namespace atelier
