// The per-thread counting behind AllocationBudget; allocation_hooks.cpp routes operator new and
// delete here in the binaries that link atelier::allocation_hooks.
#include "allocation_budget.hpp"

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace atelier {

namespace {

std::atomic<bool> hooksInstalled{false};

struct BudgetState {
  bool active = false;
  bool exceeded = false;
  long long live = 0;
  long long limit = 0;
};

thread_local BudgetState budget;

}  // namespace

namespace detail {

void markAllocationHooksInstalled() {
  hooksInstalled.store(true);
}

void* allocate(std::size_t size, std::size_t alignment, bool nothrow) {
  if (size == 0) size = 1;
  void* p = nullptr;
  if (alignment > alignof(std::max_align_t)) {
    if (posix_memalign(&p, alignment, size) != 0) p = nullptr;
  } else {
    p = std::malloc(size);
  }
  if (p && budget.active) {
    budget.live += static_cast<long long>(malloc_usable_size(p));
    if (budget.live > budget.limit) {
      budget.live -= static_cast<long long>(malloc_usable_size(p));
      budget.exceeded = true;
      std::free(p);
      p = nullptr;
    }
  }
  if (!p && !nothrow) throw std::bad_alloc();
  return p;
}

void release(void* p) noexcept {
  if (!p) return;
  if (budget.active) budget.live -= static_cast<long long>(malloc_usable_size(p));
  std::free(p);
}

}  // namespace detail

AllocationBudget::AllocationBudget(std::size_t limitBytes) {
  budget = BudgetState{true, false, 0, static_cast<long long>(limitBytes)};
}

AllocationBudget::~AllocationBudget() {
  budget.active = false;
}

bool AllocationBudget::exceeded() const {
  return budget.exceeded;
}

bool allocationBudgetsEnforced() {
  return hooksInstalled.load();
}

}  // namespace atelier
