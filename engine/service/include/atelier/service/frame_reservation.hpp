#pragma once
// One render worker's share of the frame-memory budget (--render-memory-mb): what it holds
// between jobs (the targets it keeps for reuse), what it takes for the frame it draws, and
// what it passes on to the encoder with the image. GL-free: the worker says what its renderer
// keeps; the unit tests drive it with numbers.
#include <chrono>
#include <cstddef>
#include <functional>

#include "atelier/service/memory_budget.hpp"

namespace atelier::engine {

class FrameReservation {
 public:
  explicit FrameReservation(MemoryBudget& budget) : budget_(budget) {}
  FrameReservation(const FrameReservation&) = delete;
  FrameReservation& operator=(const FrameReservation&) = delete;
  ~FrameReservation() { release(); }

  std::size_t held() const { return held_; }

  // Holds `bytes` (the targets the renderer keeps after its warm-up) if they are free now.
  // False, holding nothing, when they are not: the worker then drops its kept targets.
  bool tryHold(std::size_t bytes);

  // Makes what this worker holds at least `bytes`. True at once when it holds that much or
  // the rest is free now. Otherwise, so that waiting workers hold nothing and cannot deadlock:
  // calls `dropKept` (the renderer frees its kept targets), gives back all it holds, calls
  // `askOthers` (idle workers give back theirs), and waits for `bytes` until `deadline` or
  // until `cancelled()`. False, holding nothing, when the wait ends without them.
  bool reserve(std::size_t bytes, std::chrono::steady_clock::time_point deadline,
               const std::function<void()>& dropKept, const std::function<void()>& askOthers,
               const std::function<bool()>& cancelled);

  struct Settled {
    std::size_t images = 0;  // passed on with the image: the encoder gives it back
    std::size_t freed = 0;   // given back now
  };
  // After a render: keeps `kept` (the targets the renderer kept, at most what is held), passes
  // `images` on with the image (none when the render failed), gives back the rest.
  Settled settle(std::size_t kept, std::size_t images, bool failed);

  // Gives back all it holds (an idle worker asked to, a context restart, the worker's end).
  void release();

 private:
  MemoryBudget& budget_;
  std::size_t held_ = 0;
};

}  // namespace atelier::engine
