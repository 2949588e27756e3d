#pragma once
// One thread that runs callbacks at their deadlines: a request's 504 arrives on time even
// while its render is still running on a worker.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <thread>

namespace atelier::server {

class DeadlineTimer {
 public:
  DeadlineTimer();
  ~DeadlineTimer();  // drops callbacks not yet due
  DeadlineTimer(const DeadlineTimer&) = delete;
  DeadlineTimer& operator=(const DeadlineTimer&) = delete;

  // Runs `fn` on the timer thread at `when` (at once if it has passed). `fn` must be short;
  // what it throws is dropped.
  void at(std::chrono::steady_clock::time_point when, std::function<void()> fn);

 private:
  void loop();
  std::mutex mutex_;
  std::condition_variable wake_;
  std::multimap<std::chrono::steady_clock::time_point, std::function<void()>> due_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace atelier::server
