#pragma once
// X-Atelier-Stream: an interactive client (the web client while dragging) names its stream of
// renders, and wants only the latest. Each new request of a stream marks the one before as
// superseded; the render pool then drops it if it is still queued, so a drag's in-between
// views never reach a GL worker. Streams are per client address, so one client cannot
// supersede another's, and at most kMaxStreams are remembered (the oldest forgotten first).
#include <atomic>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace atelier::server {

class RenderStreams {
 public:
  static constexpr std::size_t kMaxStreams = 4096;
  using Flag = std::shared_ptr<std::atomic<bool>>;

  // The flag of a new request on `key` (client + stream); the previous request's flag is set.
  Flag next(const std::string& key) {
    auto flag = std::make_shared<std::atomic<bool>>(false);
    std::lock_guard lock(mutex_);
    if (auto it = index_.find(key); it != index_.end()) {
      it->second->second->store(true);
      order_.erase(it->second);
      index_.erase(it);
    }
    order_.push_front({key, flag});
    index_[key] = order_.begin();
    if (order_.size() > kMaxStreams) {
      index_.erase(order_.back().first);
      order_.pop_back();
    }
    return flag;
  }

  // The request with `flag` is answered: forget its stream if it is still the latest.
  void done(const std::string& key, const Flag& flag) {
    std::lock_guard lock(mutex_);
    if (auto it = index_.find(key); it != index_.end() && it->second->second == flag) {
      order_.erase(it->second);
      index_.erase(it);
    }
  }

  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return order_.size();
  }

 private:
  using Entry = std::pair<std::string, Flag>;
  mutable std::mutex mutex_;
  std::list<Entry> order_;  // newest first
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
};

}  // namespace atelier::server
