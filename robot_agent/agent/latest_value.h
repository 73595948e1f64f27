#pragma once
// The newest value handed from one producer thread to one consumer thread (a triple buffer):
// publish() and take() never allocate, lock or block, and never tear a value. The producer
// always has a free slot; the consumer gets the latest complete value, older ones are dropped.
// seek-agent's FRI thread publishes the robot's state through it at 1 kHz.

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace seek::agent {

template <class T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "copying must not allocate");
  static_assert(std::atomic<std::uint8_t>::is_always_lock_free);

 public:
  // Producer: write into the back slot, then swap it with the middle one and mark it fresh.
  void publish(const T& value) {
    slots_[back_] = value;
    const std::uint8_t previous =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = previous & kIndex;
  }

  // Consumer: true and the newest value if one was published since the last take.
  bool take(T& out) {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndex;
    out = slots_[front_];
    return true;
  }

 private:
  static constexpr std::uint8_t kFresh = 4, kIndex = 3;
  std::array<T, 3> slots_{};
  std::uint8_t back_ = 0;                // producer's
  std::uint8_t front_ = 1;               // consumer's
  std::atomic<std::uint8_t> middle_{2};  // shared: index | kFresh
};

}  // namespace seek::agent
