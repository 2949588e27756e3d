// Replaces the global operator new/delete (all forms route to malloc/free, as the default ones
// do) so that allocations can be counted against a thread's AllocationBudget. Outside a budget
// the only extra cost is one thread-local flag test.
//
// An object library, not part of atelier_import: a replaced operator new is a whole-process
// choice (and it hides new/delete mismatches from ASan, whose allocator then sees only malloc),
// so each executable opts in by linking atelier::allocation_hooks. atelier-bin does (its import
// workers, in-process imports and `atelier render` bound the import heap); the unit tests and
// the HTTP side do not.
#include <new>

#include "allocation_budget.hpp"

namespace {
const bool kInstalled = (atelier::detail::markAllocationHooksInstalled(), true);
}  // namespace

using atelier::detail::allocate;
using atelier::detail::release;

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
