// The counting allocation functions behind tests/support/allocation_guard.h.

#include "tests/support/allocation_guard.h"

#include <Eigen/Core>
#include <atomic>
#include <cstdlib>
#include <new>

// GCC says __SANITIZE_ADDRESS__; clang says __has_feature(address_sanitizer).
#if defined(__SANITIZE_ADDRESS__)
#define SEEK_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SEEK_UNDER_ASAN 1
#endif
#endif

namespace {
thread_local bool counting = false;
std::atomic<long> allocations{0}, frees{0};

void count_allocation() {
  if (counting) ++allocations;
}
void count_free() {
  if (counting) ++frees;
}

}  // namespace

#if !defined(SEEK_UNDER_ASAN)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);
void* malloc(std::size_t size) {
  count_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count_allocation();
  return __libc_realloc(p, size);
}
void free(void* p) {
  if (p) count_free();
  __libc_free(p);
}
}
#endif

// Replacement allocation functions over malloc and free, as the standard allows; GCC's
// -Wmismatched-new-delete cannot see that the pair is replaced together.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
#if defined(SEEK_UNDER_ASAN)
  count_allocation();  // otherwise malloc counts it
#endif
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept {
#if defined(SEEK_UNDER_ASAN)
  if (p) count_free();
#endif
  std::free(p);
}
void operator delete[](void* p) noexcept { operator delete(p); }
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
void operator delete[](void* p, std::size_t) noexcept { operator delete(p); }
#pragma GCC diagnostic pop

namespace seek::testing {

AllocationGuard::AllocationGuard(bool eigen_guard)
    : allocations_(allocations.load()), frees_(frees.load()), eigen_guard_(eigen_guard) {
  counting = true;
#ifdef EIGEN_RUNTIME_NO_MALLOC
  if (eigen_guard_) Eigen::internal::set_is_malloc_allowed(false);
#endif
}

long AllocationGuard::release() {
  if (counting_) {
    counting_ = false;
    counting = false;
#ifdef EIGEN_RUNTIME_NO_MALLOC
    if (eigen_guard_) Eigen::internal::set_is_malloc_allowed(true);
#endif
  }
  return allocations.load() - allocations_ + frees.load() - frees_;
}

}  // namespace seek::testing
