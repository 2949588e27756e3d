#pragma once
// A per-thread cap on heap memory held through operator new, so that a malicious or corrupt
// model file ("353535235358 vertices") makes Assimp fail with std::bad_alloc instead of
// swallowing the machine's memory. Only allocations made by the thread that holds the budget,
// while it holds it, are counted, and only in executables that link atelier::allocation_hooks.
#include <cstddef>

namespace atelier {

class AllocationBudget {
 public:
  // Starts counting this thread's live operator-new bytes; allocations that would take the
  // count above `limitBytes` throw std::bad_alloc. Budgets do not nest.
  explicit AllocationBudget(std::size_t limitBytes);
  ~AllocationBudget();
  AllocationBudget(const AllocationBudget&) = delete;
  AllocationBudget& operator=(const AllocationBudget&) = delete;

  // True when an allocation was refused while this budget was active.
  bool exceeded() const;
};

// True when this executable links atelier::allocation_hooks (allocation_hooks.cpp): only then
// does an AllocationBudget count anything. Without them a budget never refuses.
bool allocationBudgetsEnforced();

namespace detail {
// What the replaced operator new and delete call (allocation_hooks.cpp).
void markAllocationHooksInstalled();
void* allocate(std::size_t size, std::size_t alignment, bool nothrow);
void release(void* p) noexcept;
}  // namespace detail

}  // namespace atelier
