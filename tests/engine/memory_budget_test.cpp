// The byte budget the render workers share: never more taken than it holds, waiting bounded by
// a deadline and a cancel check, and what is given back wakes a waiter.
#include <gtest/gtest.h>

#include <future>
#include <thread>

#include "atelier/service/memory_budget.hpp"

namespace atelier::engine {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

TEST(MemoryBudget, NeverTakesMoreThanItHolds) {
  MemoryBudget b(100);
  EXPECT_TRUE(b.tryTake(60));
  EXPECT_FALSE(b.tryTake(41));
  EXPECT_TRUE(b.tryTake(40));
  EXPECT_EQ(b.used(), 100u);
  b.give(70);
  EXPECT_EQ(b.used(), 30u);
  EXPECT_EQ(b.peak(), 100u);
  b.give(1000);  // more than taken: nothing below zero
  EXPECT_EQ(b.used(), 0u);
  EXPECT_FALSE(b.take(101, Clock::now() + 1h)) << "more than the capacity can never fit";
}

TEST(MemoryBudget, AWaiterIsWokenWhenEnoughIsGivenBack) {
  MemoryBudget b(100);
  ASSERT_TRUE(b.tryTake(80));
  auto waiter = std::async(std::launch::async, [&] { return b.take(50, Clock::now() + 10s); });
  EXPECT_EQ(waiter.wait_for(100ms), std::future_status::timeout) << "took what was not free";
  b.give(40);
  EXPECT_TRUE(waiter.get());
  EXPECT_EQ(b.used(), 90u);
}

TEST(MemoryBudget, WaitingEndsAtTheDeadlineOrWhenCancelled) {
  MemoryBudget b(100);
  ASSERT_TRUE(b.tryTake(100));
  const auto start = Clock::now();
  EXPECT_FALSE(b.take(1, start + 150ms));
  EXPECT_GE(Clock::now() - start, 150ms);
  std::atomic<bool> cancel{false};
  auto waiter = std::async(std::launch::async, [&] {
    return b.take(1, Clock::now() + 1h, [&] { return cancel.load(); });
  });
  std::this_thread::sleep_for(50ms);
  cancel = true;
  EXPECT_EQ(waiter.wait_for(2s), std::future_status::ready) << "the cancel check was not polled";
  EXPECT_FALSE(waiter.get());
  EXPECT_EQ(b.used(), 100u);
}

}  // namespace
}  // namespace atelier::engine
