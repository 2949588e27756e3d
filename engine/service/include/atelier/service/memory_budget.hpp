#pragma once
// A byte budget shared by threads: render workers take what a frame may need before they
// start it and give back what they do not keep, so frames in flight never hold more than the
// budget together (--render-memory-mb).
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>

namespace atelier::engine {

class MemoryBudget {
 public:
  explicit MemoryBudget(std::size_t capacity) : capacity_(capacity) {}

  std::size_t capacity() const { return capacity_; }
  std::size_t used() const;
  std::size_t peak() const;  // the most ever taken at once

  // Takes `bytes` if that many are free now.
  bool tryTake(std::size_t bytes);
  // Waits until `bytes` are free and takes them. Returns false, taking nothing, when `bytes`
  // exceed the capacity, `deadline` passes first or `cancelled` (checked every 50 ms) is true.
  bool take(std::size_t bytes, std::chrono::steady_clock::time_point deadline,
            const std::function<bool()>& cancelled = {});
  // Gives back bytes taken before.
  void give(std::size_t bytes);

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  std::size_t used_ = 0, peak_ = 0;
};

}  // namespace atelier::engine
