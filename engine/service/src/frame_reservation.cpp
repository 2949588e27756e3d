#include "atelier/service/frame_reservation.hpp"

#include <algorithm>

namespace atelier::engine {

bool FrameReservation::tryHold(std::size_t bytes) {
  release();
  if (!budget_.tryTake(bytes)) return false;
  held_ = bytes;
  return true;
}

bool FrameReservation::reserve(std::size_t bytes, std::chrono::steady_clock::time_point deadline,
                               const std::function<void()>& dropKept,
                               const std::function<void()>& askOthers,
                               const std::function<bool()>& cancelled) {
  if (bytes <= held_) return true;
  if (budget_.tryTake(bytes - held_)) {
    held_ = bytes;
    return true;
  }
  if (dropKept) dropKept();
  release();
  if (askOthers) askOthers();
  if (!budget_.take(bytes, deadline, cancelled)) return false;
  held_ = bytes;
  return true;
}

FrameReservation::Settled FrameReservation::settle(std::size_t kept, std::size_t images,
                                                   bool failed) {
  kept = std::min(kept, held_);
  Settled s;
  s.images = failed ? 0 : std::min(images, held_ - kept);
  s.freed = held_ - kept - s.images;
  budget_.give(s.freed);
  held_ = kept;
  return s;
}

void FrameReservation::release() {
  budget_.give(held_);
  held_ = 0;
}

}  // namespace atelier::engine
