#pragma once
// Reproducible random numbers: the same seed gives the same numbers with every compiler and
// standard library. The engine is std::mt19937_64 (its output is fixed by the C++ standard);
// the transforms to uniform and normal variates are seek's own, because the standard's
// distributions differ between standard libraries.

#include <cstdint>
#include <random>

namespace seek {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t bits() { return engine_(); }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  // Uniform in (0, 1): never 0, so it is safe under log().
  double uniform_open() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }

  // Uniform integer in [0, n), unbiased (rejection of the short last interval). n > 0.
  std::uint64_t below(std::uint64_t n);

  // Standard normal by the 256-layer ziggurat (Marsaglia & Tsang 2000). The layer index and
  // the uniform come from disjoint bits of one 64-bit draw (the fix of Leong et al. 2005 to the
  // original's correlated bits); the tables are frozen literals (gen_ziggurat_tables.py).
  // std::exp/std::log run only on the ~1.5 % of draws that land in a wedge or the tail.
  double normal();

 private:
  std::mt19937_64 engine_;
};

}  // namespace seek
