#pragma once
// The render pool's queue policy, without threads or GL: two lanes, per-client fairness, and
// what a worker does with a task when it takes it. RenderPool holds one under its mutex; the
// unit tests drive it with fake tasks and explicit times.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>

#include "atelier/service/render_service.hpp"

namespace atelier::engine {

struct QueuedRender {
  RenderTask task;
  RenderCallback done;
  std::chrono::steady_clock::time_point queued;
};

// Two lanes: cheap jobs go first, so a small render never waits behind a queue of heavy ones;
// while heavy ones wait, every (kCheapPerHeavy + 1)-th pick is heavy, so neither lane starves
// whatever the machine's speed. Within a lane, the oldest job of the client served longest ago
// goes first: one client's burst cannot push everyone else's jobs back. Not thread-safe.
class RenderQueue {
 public:
  static constexpr int kCheapPerHeavy = 4;

  // `capacity` bounds push(); the fairness memory is kept to 4 x capacity clients.
  explicit RenderQueue(std::size_t capacity) : capacity_(capacity) {}

  // Queues a render in its lane. False (and `render` untouched) when the queue is full.
  bool push(QueuedRender&& render, bool cheap);
  // A heavy render that stepped aside for a cheap one (waiting for frame memory) goes back to
  // the head of its lane, whatever the capacity.
  void pushFrontHeavy(QueuedRender&& render);
  // Takes the next render by the policy above; nothing when both lanes are empty.
  std::optional<QueuedRender> takeNext();

  std::size_t size() const { return cheap_.size() + heavy_.size(); }
  std::size_t capacity() const { return capacity_; }
  bool hasCheap() const { return !cheap_.empty(); }
  std::size_t clientsRemembered() const { return lastServed_.size(); }

 private:
  std::size_t capacity_;
  std::deque<QueuedRender> cheap_, heavy_;
  int cheapStreak_ = 0;  // cheap renders taken since the last heavy one
  // Clients by the pick they were last served at (never served: absent, counts as 0).
  std::map<std::string, std::uint64_t> lastServed_;
  std::uint64_t picks_ = 0;
};

// What a worker does with a render it has just taken, before any GL work.
enum class StartDecision {
  kRender,
  kShuttingDown,  // the shutdown's grace ran out while it was queued
  kAbandoned,     // nobody wants it any more (its client left)
  kSuperseded,    // ... because a newer request of its stream arrived
  kTimedOut,      // its deadline passed while it was queued
  kTooLate,       // what is left of its deadline is shorter than such a job takes here
};

// `expectedMs`: what such a job takes here (RenderCosts), when known. Pure: the time is given.
StartDecision decideStart(const RenderTask& task, std::chrono::steady_clock::time_point now,
                          std::chrono::steady_clock::time_point abandonAfter,
                          std::optional<double> expectedMs);

// The outcome a render that is not started is answered with (queueMs and expectedMs aside).
RenderOutcome notStarted(StartDecision decision);

}  // namespace atelier::engine
