#include "atelier/service/render_queue.hpp"

#include <cstdint>
#include <utility>

namespace atelier::engine {

bool RenderQueue::push(QueuedRender&& render, bool cheap) {
  if (size() >= capacity_) return false;
  (cheap ? cheap_ : heavy_).push_back(std::move(render));
  return true;
}

void RenderQueue::pushFrontHeavy(QueuedRender&& render) {
  heavy_.push_front(std::move(render));
}

std::optional<QueuedRender> RenderQueue::takeNext() {
  const bool heavyTurn = !heavy_.empty() && (cheap_.empty() || cheapStreak_ >= kCheapPerHeavy);
  std::deque<QueuedRender>& lane = heavyTurn ? heavy_ : cheap_;
  if (lane.empty()) return std::nullopt;
  cheapStreak_ = heavyTurn ? 0 : cheapStreak_ + 1;
  // The oldest render of the client served longest ago (never served: 0); ties go to the
  // oldest.
  auto pick = lane.begin();
  std::uint64_t pickServed = UINT64_MAX;
  for (auto it = lane.begin(); it != lane.end(); ++it) {
    const auto known = lastServed_.find(it->task.client);
    const std::uint64_t served = known == lastServed_.end() ? 0 : known->second;
    if (served < pickServed) {
      pick = it;
      pickServed = served;
      if (served == 0) break;
    }
  }
  std::optional<QueuedRender> taken(std::move(*pick));
  lane.erase(pick);
  lastServed_[taken->task.client] = ++picks_;
  // Forget clients that have nothing queued once there are many (the map stays small).
  if (lastServed_.size() > 4 * capacity_) {
    std::map<std::string, std::uint64_t> waiting;
    for (const std::deque<QueuedRender>* l : {&cheap_, &heavy_})
      for (const QueuedRender& r : *l) waiting[r.task.client] = lastServed_[r.task.client];
    lastServed_ = std::move(waiting);
  }
  return taken;
}

StartDecision decideStart(const RenderTask& task, std::chrono::steady_clock::time_point now,
                          std::chrono::steady_clock::time_point abandonAfter,
                          std::optional<double> expectedMs) {
  if (now >= abandonAfter) return StartDecision::kShuttingDown;
  if (task.unwanted())
    return task.wasSuperseded() ? StartDecision::kSuperseded : StartDecision::kAbandoned;
  if (now > task.deadline) return StartDecision::kTimedOut;
  // A job that would be cut off at its deadline is not started: the worker takes one that can
  // finish (under overload, the images per minute stay near what one client gets).
  if (expectedMs && now + std::chrono::duration<double, std::milli>(*expectedMs) > task.deadline)
    return StartDecision::kTooLate;
  return StartDecision::kRender;
}

RenderOutcome notStarted(StartDecision decision) {
  RenderOutcome outcome;
  switch (decision) {
    case StartDecision::kRender: break;
    case StartDecision::kShuttingDown: outcome.shuttingDown = true; break;
    case StartDecision::kSuperseded: outcome.superseded = true; [[fallthrough]];
    case StartDecision::kAbandoned: outcome.abandoned = true; break;
    case StartDecision::kTimedOut: outcome.timedOut = true; break;
    case StartDecision::kTooLate: outcome.tooLate = true; break;
  }
  return outcome;
}

}  // namespace atelier::engine
