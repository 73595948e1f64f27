#pragma once
// A bounded single-producer single-consumer queue: the real-time boundary of seek-agent. Push
// and pop never allocate, lock or block (a full queue refuses the push; the caller counts it).
// Copying a T must not allocate: plain structs and fixed-size Eigen types.

#include <array>
#include <atomic>
#include <cstddef>
#include <type_traits>

namespace seek::agent {

template <class T, std::size_t Capacity>
class SpscQueue {
  static_assert(std::is_copy_assignable_v<T> && std::is_default_constructible_v<T>);
  static_assert((Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");

 public:
  bool push(const T& value) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) == Capacity) return false;
    slots_[tail & (Capacity - 1)] = value;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  bool pop(T& out) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    out = slots_[head & (Capacity - 1)];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  bool empty() const {
    return head_.load(std::memory_order_acquire) == tail_.load(std::memory_order_acquire);
  }

 private:
  std::array<T, Capacity> slots_{};
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
};

}  // namespace seek::agent
