#pragma once
// Tests synchronise on events, not on time: eventually() polls a condition until it holds, and
// fails with a message once its deadline passes. Use it as
//   ASSERT_TRUE(eventually([&] { return store.count() == 3; }, 10s, "three outcomes stored"));
// A fixed sleep as a wait, or a poll loop that carries on silently after its deadline, is a
// flaky test waiting to happen on a loaded 2-core machine.

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

namespace seek::testing {

template <class Condition>
::testing::AssertionResult eventually(
    Condition&& condition, std::chrono::milliseconds timeout, const std::string& what,
    std::chrono::milliseconds poll = std::chrono::milliseconds(10)) {
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + timeout;
  while (true) {
    if (condition()) return ::testing::AssertionSuccess();
    if (std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(poll);
  }
  return ::testing::AssertionFailure()
         << "timed out after " << timeout.count() << " ms waiting for: " << what;
}

}  // namespace seek::testing
