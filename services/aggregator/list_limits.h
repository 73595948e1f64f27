#pragma once
// How many trials one ListTrials call (gRPC or the dashboard's /api/trials) returns.

#include <cstdint>

namespace seek::aggregate {

inline constexpr std::uint32_t kDefaultListLimit = 20, kMaxListLimit = 1000;

}  // namespace seek::aggregate
