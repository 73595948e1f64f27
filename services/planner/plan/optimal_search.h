#pragma once
// The bound of optimal search (Koopman 1946; Stone, Theory of Optimal Search, 1975): a path
// that catches the hole whenever it passes within W/2 of it sweeps at most an area W v t by time
// t, so no search finds the hole by then with more probability than the largest mass any region
// of that area holds - the mass of the density's highest-density region of that area:
//   P*(t) = M(W v t),   M(A) = max { P(R) : |R| = A }.
// For a 2-D Gaussian M(A) = 1 - exp(-A / (2 pi sqrt|S|)); for a uniform disc min(1, A / pi R^2).

#include <array>
#include <cstdint>
#include <vector>

#include "services/planner/learn/gaussian.h"
#include "services/planner/plan/search_plan.h"

namespace seek::plan {

class OptimalSearchBound {
 public:
  // Over the first two coordinates (x, y; m) of `mixture`. One Gaussian: the closed form. A
  // mixture: its highest-density regions from `samples` draws of seek::Random(seed) - with the
  // draws sorted by density, the top k hold mass k/n and area sum 1/p(x_i) / n - so the same
  // mixture always gives the same bound.
  static OptimalSearchBound of_mixture(const learn::GaussianMixture& mixture,
                                       std::uint64_t seed = 1, int samples = 20000);
  // Holes uniform in a disc of `radius` m (seek-sim's --start-radius).
  static OptimalSearchBound of_disc(double radius);

  // The most probability any region of `area` m^2 holds.
  double mass_within(double area) const;
  // P*(t): `sweep_rate` = W v, m^2/s.
  double by(double time, double sweep_rate) const { return mass_within(sweep_rate * time); }

 private:
  enum class Kind { kGaussian, kDisc, kRegions };
  Kind kind_ = Kind::kDisc;
  double scale_ = 0;          // m^2: 2 pi sqrt|S| (Gaussian) or pi R^2 (disc)
  std::vector<double> area_;  // kRegions: the area of the top k+1 draws' region
};

// A path's P(found by t) under `distribution` (its marginal over plane coordinates `plane`)
// when a pass within sweep_width / 2 of the hole finds it: the fraction of `samples` draws of
// seek::Random(seed) that the path's waypoints (t, pose) come that close to by each of
// `times` evenly spaced instants up to the path's end. Deterministic for the same inputs.
DetectionForecast forecast_detection(const learn::GaussianMixture& distribution,
                                     const std::array<Eigen::Index, 2>& plane,
                                     const Eigen::VectorXd& t, const Eigen::MatrixXd& pose,
                                     double sweep_width, int times = 21, int samples = 4000,
                                     std::uint64_t seed = 1);

}  // namespace seek::plan
