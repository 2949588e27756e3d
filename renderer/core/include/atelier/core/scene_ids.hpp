#pragma once
// Scene::id values: unique in the process (per-context GPU caches are keyed by them).
#include <cstdint>

namespace atelier {

std::uint64_t newSceneId();

}  // namespace atelier
