// Replaces the global operator new/delete (all forms route to malloc/free, as the default ones
// do) so that allocations can be counted against a thread's AllocationBudget. Outside a budget
// the only extra cost is one thread-local flag test.
#include "allocation_budget.hpp"

#include <malloc.h>

#include <cstdlib>
#include <new>

namespace atelier {

namespace {

struct BudgetState {
  bool active = false;
  bool exceeded = false;
  long long live = 0;
  long long limit = 0;
};

thread_local BudgetState budget;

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

}  // namespace

AllocationBudget::AllocationBudget(std::size_t limitBytes) {
  budget = BudgetState{true, false, 0, static_cast<long long>(limitBytes)};
}

AllocationBudget::~AllocationBudget() {
  budget.active = false;
}

bool AllocationBudget::exceeded() const {
  return budget.exceeded;
}

}  // namespace atelier

using atelier::allocate;
using atelier::release;

void* operator new(std::size_t n) {
  return allocate(n, 0, false);
}
void* operator new[](std::size_t n) {
  return allocate(n, 0, false);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n, 0, true);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n, 0, true);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return allocate(n, static_cast<std::size_t>(a), false);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return allocate(n, static_cast<std::size_t>(a), false);
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, static_cast<std::size_t>(a), true);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, static_cast<std::size_t>(a), true);
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete[](void* p) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  release(p);
}
