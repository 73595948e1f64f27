#pragma once
// A Cyclone DDS configuration for one test: loopback with multicast switched on (lo lacks the
// MULTICAST flag here), room for 200 participants, and a discovery tag no other test run
// shares, so parallel ctest jobs never see each other's fleets.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>

namespace seek::testing {

inline std::string dds_test_config() {
  static std::atomic<int> serial{0};
  const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
  const std::string tag = "seek-test-" + std::to_string(getpid()) + "-" + std::to_string(serial++) +
                          "-" + std::to_string(now % 1000000007);
  return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\" "
         "multicast=\"true\"/>"
         "</Interfaces><AllowMulticast>true</AllowMulticast></General><Discovery><Tag>" +
         tag +
         "</Tag><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>200</"
         "MaxAutoParticipantIndex>"
         "</Discovery></Domain></CycloneDDS>";
}

}  // namespace seek::testing
