#include "atelier/service/scene_residency.hpp"

#include <algorithm>

namespace atelier::engine {

std::vector<std::uint64_t> SceneResidency::use(std::shared_ptr<const Scene> scene) {
  const auto known = std::find_if(scenes_.begin(), scenes_.end(),
                                  [&](const auto& s) { return s->id == scene->id; });
  if (known != scenes_.end()) {
    bytes_ -= (*known)->bytes();
    scenes_.erase(known);
  }
  bytes_ += scene->bytes();
  scenes_.push_back(std::move(scene));
  std::vector<std::uint64_t> forget;
  while (scenes_.size() > 1 && (scenes_.size() > maxScenes_ || bytes_ > maxBytes_)) {
    bytes_ -= scenes_.front()->bytes();
    forget.push_back(scenes_.front()->id);
    scenes_.pop_front();
  }
  return forget;
}

std::vector<std::uint64_t> SceneResidency::clear() {
  std::vector<std::uint64_t> ids;
  for (const auto& s : scenes_) ids.push_back(s->id);
  scenes_.clear();
  bytes_ = 0;
  return ids;
}

}  // namespace atelier::engine
