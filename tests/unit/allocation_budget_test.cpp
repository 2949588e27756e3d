#include <gtest/gtest.h>

#include <memory>
#include <new>
#include <vector>

#include "allocation_budget.hpp"

namespace atelier {
namespace {

TEST(AllocationBudget, EnforcedInAnExecutableThatLinksTheHooks) {
  EXPECT_TRUE(allocationBudgetsEnforced());
}

TEST(AllocationBudget, RefusesAllocationsBeyondTheLimit) {
  AllocationBudget budget(1 << 20);
  std::vector<char> small(100 << 10);  // within budget
  EXPECT_THROW(std::vector<char>(8 << 20), std::bad_alloc);
  EXPECT_TRUE(budget.exceeded());
}

TEST(AllocationBudget, FreedMemoryReturnsToTheBudget) {
  AllocationBudget budget(4 << 20);
  for (int i = 0; i < 50; ++i) std::vector<char> chunk(3 << 20);  // 150 MiB in turn, 3 at once
  EXPECT_FALSE(budget.exceeded());
}

TEST(AllocationBudget, InactiveOutsideItsScope) {
  { AllocationBudget budget(1 << 10); }
  auto big = std::make_unique<char[]>(64 << 20);
  big[0] = 1;
  EXPECT_EQ(big[0], 1);
}

}  // namespace
}  // namespace atelier
