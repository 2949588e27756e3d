#include "atelier/service/memory_budget.hpp"

#include <algorithm>

namespace atelier::engine {

std::size_t MemoryBudget::used() const {
  std::lock_guard lock(mutex_);
  return used_;
}

std::size_t MemoryBudget::peak() const {
  std::lock_guard lock(mutex_);
  return peak_;
}

bool MemoryBudget::tryTake(std::size_t bytes) {
  std::lock_guard lock(mutex_);
  if (bytes > capacity_ - used_) return false;
  used_ += bytes;
  peak_ = std::max(peak_, used_);
  return true;
}

bool MemoryBudget::take(std::size_t bytes, std::chrono::steady_clock::time_point deadline,
                        const std::function<bool()>& cancelled) {
  if (bytes > capacity_) return false;
  std::unique_lock lock(mutex_);
  while (bytes > capacity_ - used_) {
    if (cancelled && cancelled()) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    freed_.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds(50)));
  }
  used_ += bytes;
  peak_ = std::max(peak_, used_);
  return true;
}

void MemoryBudget::give(std::size_t bytes) {
  {
    std::lock_guard lock(mutex_);
    used_ -= std::min(bytes, used_);
  }
  freed_.notify_all();
}

}  // namespace atelier::engine
