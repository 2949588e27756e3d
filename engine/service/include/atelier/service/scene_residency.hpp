#pragma once
// The scenes whose GPU copies one render worker keeps (with llvmpipe: in this process's RAM):
// the most recently drawn, within a count and a byte budget; the scene about to be drawn is
// kept whatever its size. It holds the scenes too, so that a copy never outlives its Scene.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <utility>
#include <vector>

#include "atelier/core/scene.hpp"

namespace atelier::engine {

class SceneResidency {
 public:
  SceneResidency(std::size_t maxScenes, std::size_t maxBytes)
      : maxScenes_(maxScenes), maxBytes_(maxBytes) {}

  // `scene` is about to be drawn: it becomes the most recent. Returns the ids of the scenes
  // whose GPU copies to forget now (the oldest, beyond the budget; never `scene`).
  std::vector<std::uint64_t> use(std::shared_ptr<const Scene> scene);
  // Forgets every scene (a context restart, the worker's end); returns their ids.
  std::vector<std::uint64_t> clear();

  std::size_t size() const { return scenes_.size(); }
  std::size_t bytes() const { return bytes_; }

 private:
  std::size_t maxScenes_, maxBytes_;
  std::deque<std::shared_ptr<const Scene>> scenes_;  // most recent last
  std::size_t bytes_ = 0;
};

}  // namespace atelier::engine
