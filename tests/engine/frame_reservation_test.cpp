// One worker's share of the frame memory as logic: what it holds, takes, waits for, keeps and
// passes on, with a real MemoryBudget and deadlines already past or far away (no GL, no sleeps).
#include <gtest/gtest.h>

#include "atelier/service/frame_reservation.hpp"

namespace atelier::engine {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

TEST(FrameReservation, TakesOnlyWhatItDoesNotHoldAlready) {
  MemoryBudget budget(100);
  FrameReservation r(budget);
  ASSERT_TRUE(r.tryHold(30));  // kept targets after the warm-up
  int dropped = 0, asked = 0;
  EXPECT_TRUE(r.reserve(
      20, Clock::now() + 1h, [&] { ++dropped; }, [&] { ++asked; }, [] { return false; }));
  EXPECT_EQ(r.held(), 30u);
  EXPECT_TRUE(r.reserve(
      80, Clock::now() + 1h, [&] { ++dropped; }, [&] { ++asked; }, [] { return false; }));
  EXPECT_EQ(r.held(), 80u);
  EXPECT_EQ(budget.used(), 80u);
  EXPECT_EQ(dropped + asked, 0);  // it was free: nobody had to give anything back
}

TEST(FrameReservation, AWorkerThatMustWaitFirstDropsWhatItKeepsAndAsksTheIdleOnes) {
  MemoryBudget budget(100);
  FrameReservation other(budget), mine(budget);
  ASSERT_TRUE(other.tryHold(60));
  ASSERT_TRUE(mine.tryHold(30));
  int dropped = 0;
  bool asked = false;
  // 80 is not free (60 + 30 taken); mine gives its 30 back before it waits, so that two
  // waiting workers never hold memory the other needs. The idle worker gives its 60 back
  // when asked: here at once.
  EXPECT_TRUE(mine.reserve(
      80, Clock::now() + 1h, [&] { ++dropped; },
      [&] {
        asked = true;
        other.release();
      },
      [] { return false; }));
  EXPECT_EQ(dropped, 1);
  EXPECT_TRUE(asked);
  EXPECT_EQ(mine.held(), 80u);
  EXPECT_EQ(budget.used(), 80u);
}

TEST(FrameReservation, AWaitThatEndsWithoutTheMemoryHoldsNothing) {
  MemoryBudget budget(100);
  FrameReservation other(budget), mine(budget);
  ASSERT_TRUE(other.tryHold(60));
  ASSERT_TRUE(mine.tryHold(30));
  EXPECT_FALSE(mine.reserve(80, Clock::now() - 1s, {}, {}, [] { return false; }));
  EXPECT_EQ(mine.held(), 0u);
  EXPECT_FALSE(mine.reserve(80, Clock::now() + 1h, {}, {}, [] { return true; }));  // cancelled
  EXPECT_EQ(mine.held(), 0u);
  EXPECT_EQ(budget.used(), 60u);
  EXPECT_FALSE(mine.tryHold(50));  // the kept targets do not fit: the worker drops them
  EXPECT_EQ(mine.held(), 0u);
}

TEST(FrameReservation, AfterARenderItKeepsItsTargetsPassesTheImagesOnAndGivesBackTheRest) {
  MemoryBudget budget(100);
  FrameReservation r(budget);
  ASSERT_TRUE(r.reserve(90, Clock::now() + 1h, {}, {}, [] { return false; }));
  const FrameReservation::Settled s = r.settle(/*kept=*/25, /*images=*/40, /*failed=*/false);
  EXPECT_EQ(s.images, 40u);
  EXPECT_EQ(s.freed, 25u);
  EXPECT_EQ(r.held(), 25u);
  EXPECT_EQ(budget.used(), 65u);  // the encoder gives its 40 back when the image is encoded
  budget.give(s.images);

  ASSERT_TRUE(r.reserve(90, Clock::now() + 1h, {}, {}, [] { return false; }));
  const FrameReservation::Settled failed = r.settle(25, 40, /*failed=*/true);
  EXPECT_EQ(failed.images, 0u);  // no image: nothing goes to the encoder
  EXPECT_EQ(failed.freed, 65u);
  // A renderer that kept more than was reserved keeps no more than is held.
  const FrameReservation::Settled clamped = r.settle(1000, 0, false);
  EXPECT_EQ(clamped.freed, 0u);
  EXPECT_EQ(r.held(), 25u);
  r.release();
  EXPECT_EQ(budget.used(), 0u);
}

}  // namespace
}  // namespace atelier::engine
