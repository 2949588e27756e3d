#pragma once
// A thread-safe LRU map bounded by the total cost (bytes) of its values.
#include <cstddef>
#include <list>
#include <mutex>
#include <optional>
#include <unordered_map>

namespace atelier::server {

template <typename Key, typename Value>
class LruCache {
 public:
  explicit LruCache(std::size_t capacity) : capacity_(capacity) {}

  std::optional<Value> get(const Key& key) {
    std::lock_guard lock(mutex_);
    auto it = index_.find(key);
    if (it == index_.end()) return std::nullopt;
    items_.splice(items_.begin(), items_, it->second);
    return it->second->value;
  }

  // Inserts or replaces; evicts least recently used entries beyond the capacity. A value larger
  // than the whole capacity is not stored.
  void put(const Key& key, Value value, std::size_t cost) {
    std::lock_guard lock(mutex_);
    if (auto it = index_.find(key); it != index_.end()) {
      size_ -= it->second->cost;
      items_.erase(it->second);
      index_.erase(it);
    }
    if (cost > capacity_) return;
    items_.push_front({key, std::move(value), cost});
    index_[key] = items_.begin();
    size_ += cost;
    while (size_ > capacity_ && !items_.empty()) {
      size_ -= items_.back().cost;
      index_.erase(items_.back().key);
      items_.pop_back();
    }
  }

  void erase(const Key& key) {
    std::lock_guard lock(mutex_);
    if (auto it = index_.find(key); it != index_.end()) {
      size_ -= it->second->cost;
      items_.erase(it->second);
      index_.erase(it);
    }
  }

  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return items_.size();
  }
  std::size_t bytes() const {
    std::lock_guard lock(mutex_);
    return size_;
  }

 private:
  struct Item {
    Key key;
    Value value;
    std::size_t cost;
  };
  mutable std::mutex mutex_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  std::list<Item> items_;
  std::unordered_map<Key, typename std::list<Item>::iterator> index_;
};

}  // namespace atelier::server
