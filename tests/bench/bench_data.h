#pragma once
// The benchmark's data set, generated identically here and in reference/sklearn_gmm.py
// (SplitMix64 + Box-Muller), so both sides fit the same numbers without a data file.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace seek::bench {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

// n samples in 6-D from 4 correlated Gaussian components of centimetre scale.
inline Eigen::MatrixXd gmm_benchmark_data(Eigen::Index n, std::uint64_t seed = 2019) {
  constexpr int kDimension = 6;
  constexpr int kComponents = 4;
  SplitMix64 random(seed);
  Eigen::MatrixXd data(n, kDimension);
  double z[kDimension];
  for (Eigen::Index i = 0; i < n; ++i) {
    const int k = static_cast<int>(random.uniform() * kComponents);
    for (int j = 0; j < kDimension; j += 2) {
      const double radius = std::sqrt(-2.0 * std::log(1.0 - random.uniform()));
      const double angle = 2.0 * std::numbers::pi * random.uniform();
      z[j] = radius * std::cos(angle);
      z[j + 1] = radius * std::sin(angle);
    }
    double previous = 0;
    for (int j = 0; j < kDimension; ++j) {
      const double mean = 0.01 * static_cast<double>((k * 7 + j * 3) % 5 - 2);
      const double scale = 0.002 * static_cast<double>(1 + (k + j) % 3);
      const double value = scale * z[j] + 0.5 * previous;
      previous = scale * z[j];
      data(i, j) = mean + value;
    }
  }
  return data;
}

// n points uniform in the unit cube [0, 1]^d.
inline Eigen::MatrixXd uniform_points(Eigen::Index n, int d, std::uint64_t seed) {
  SplitMix64 random(seed);
  Eigen::MatrixXd p(n, d);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int j = 0; j < d; ++j) p(i, j) = random.uniform();
  }
  return p;
}

// n points from the standard normal in d dimensions (Box-Muller on SplitMix64).
inline Eigen::MatrixXd gaussian_points(Eigen::Index n, int d, std::uint64_t seed) {
  SplitMix64 random(seed);
  Eigen::MatrixXd p(n, d);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int j = 0; j < d; ++j) {
      const double radius = std::sqrt(-2.0 * std::log(1.0 - random.uniform()));
      p(i, j) = radius * std::cos(2.0 * std::numbers::pi * random.uniform());
    }
  }
  return p;
}

}  // namespace seek::bench
