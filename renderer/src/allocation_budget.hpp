#pragma once
// A per-thread cap on heap memory held through operator new, so that a malicious or corrupt
// model file ("353535235358 vertices") makes Assimp fail with std::bad_alloc instead of
// swallowing the machine's memory. Only allocations made by the thread that holds the budget,
// while it holds it, are counted.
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

}  // namespace atelier
