#include "deadline_timer.hpp"

namespace atelier::server {

DeadlineTimer::DeadlineTimer() : thread_(&DeadlineTimer::loop, this) {}

DeadlineTimer::~DeadlineTimer() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void DeadlineTimer::at(std::chrono::steady_clock::time_point when, std::function<void()> fn) {
  {
    std::lock_guard lock(mutex_);
    due_.emplace(when, std::move(fn));
  }
  wake_.notify_all();
}

void DeadlineTimer::loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (due_.empty()) {
      wake_.wait(lock);
      continue;
    }
    const auto next = due_.begin()->first;
    if (std::chrono::steady_clock::now() < next) {
      wake_.wait_until(lock, next);
      continue;
    }
    std::function<void()> fn = std::move(due_.begin()->second);
    due_.erase(due_.begin());
    lock.unlock();
    try {
      fn();
    } catch (...) {
      // A late answer that fails to send loses nothing but itself.
    }
    lock.lock();
  }
}

}  // namespace atelier::server
