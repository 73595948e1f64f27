#include "services/base/random.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <vector>

namespace seek {
namespace {

TEST(Random, EngineIsTheStandardsMt19937_64) {
  // The C++ standard fixes the 10000th output of a default-seeded mt19937_64.
  std::mt19937_64 reference;
  reference.discard(9999);
  EXPECT_EQ(reference(), 9981545732273789042ull);
  Random random(5489u);
  for (int i = 0; i < 9999; ++i) random.bits();
  EXPECT_EQ(random.bits(), 9981545732273789042ull);
}

TEST(Random, UniformStaysInItsInterval) {
  Random random(1);
  for (int i = 0; i < 100000; ++i) {
    const double u = random.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double open = random.uniform_open();
    ASSERT_GT(open, 0.0);
    ASSERT_LT(open, 1.0);
  }
}

TEST(Random, BelowIsUnbiased) {
  Random random(2);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) ++counts[random.below(7)];
  for (int c : counts) EXPECT_NEAR(c, n / 7, 5 * std::sqrt(n / 7.0));
}

TEST(Random, NormalMomentsAndTails) {
  Random random(3);
  const int n = 2000000;
  double sum = 0, squares = 0, cubes = 0, fourth = 0;
  int beyond3 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = random.normal();
    sum += z;
    squares += z * z;
    cubes += z * z * z;
    fourth += z * z * z * z;
    beyond3 += std::fabs(z) > 3 ? 1 : 0;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.005);
  EXPECT_NEAR(squares / n, 1.0, 0.005);
  EXPECT_NEAR(cubes / n, 0.0, 0.02);
  EXPECT_NEAR(fourth / n, 3.0, 0.03);
  // P(|Z| > 3) = 0.0026998
  EXPECT_NEAR(static_cast<double>(beyond3) / n, 0.0026998, 0.0002);
}

TEST(Random, NormalGoldenValuesForSeed42) {
  // Pinned: a change here changes every TSHIX plan. Bits, not decimals.
  Random random(42);
  std::vector<std::uint64_t> bits;
  for (int i = 0; i < 6; ++i) bits.push_back(std::bit_cast<std::uint64_t>(random.normal()));
  const std::vector<std::uint64_t> expected = {
      0x3fde02d9701cd2a1ull,  // 0.46892391155715002
      0x3fd689402b4e11c7ull,  // 0.35212711552619819
      0x3ff75a050bac1cfbull,  // 1.4594774681043521
      0xbff625c82cf23ea3ull,  // -1.3842241054261784
      0x3ff7d299402d841full,  // 1.4889156825013357
      0xbff44c1c2cf0af51ull,  // -1.2685815577960577
  };
  EXPECT_EQ(bits, expected);
}

}  // namespace
}  // namespace seek
