#pragma once
// The allocation guard: the heap operations of the calling thread, counted over a span, to
// prove that a real-time path allocates nothing. Linking seek_test_allocation_guard replaces
// the program's operator new and delete and, outside AddressSanitizer (which owns malloc),
// malloc, calloc, realloc and free through glibc's __libc_* entry points, which is where
// Eigen's aligned allocations go. Counting is per thread, so other threads may allocate freely.
//
//   AllocationGuard guard;        // counting starts, and Eigen refuses the heap (see below)
//   controller.cycle(...);
//   EXPECT_EQ(guard.release(), 0);

namespace seek::testing {

class AllocationGuard {
 public:
  // With `eigen_guard`, Eigen refuses heap allocation too (EIGEN_RUNTIME_NO_MALLOC, active
  // where NDEBUG is not) - but its flag is process-wide, so not while another thread (a plan
  // client planning in-process) may allocate Eigen matrices.
  explicit AllocationGuard(bool eigen_guard = true);
  ~AllocationGuard() { release(); }
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;

  // Heap operations (allocations and frees) of this thread since construction; counting stops.
  long release();

 private:
  long allocations_, frees_;
  bool eigen_guard_;
  bool counting_ = true;
};

}  // namespace seek::testing
