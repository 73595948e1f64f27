// The bound of optimal search: Koopman's closed form for one Gaussian, the highest-density
// regions of a mixture agreeing with it, the disc, and the issue's worked figure.

#include "services/planner/plan/optimal_search.h"

#include <gtest/gtest.h>

#include <cmath>

#include "services/base/error.h"

namespace seek::plan {
namespace {

learn::GaussianComponent component(double weight, double x, double sigma) {
  learn::GaussianComponent c;
  c.weight = weight;
  c.mean = Eigen::Vector2d(x, 0);
  c.covariance = Eigen::Matrix2d::Identity() * sigma * sigma;
  return c;
}

TEST(OptimalSearchBound, AGaussianOfFourteenMillimetresIsFoundByAHundredSecondsAtMostThreeInFour) {
  // sigma 14 mm, W 1.7 mm, v 10 mm/s: 74 % by 100 s, 95 % by 220 s.
  learn::GaussianMixture gaussian;
  gaussian.components = {component(1, 0, 0.014)};
  const OptimalSearchBound bound = OptimalSearchBound::of_mixture(gaussian);
  const double sweep_rate = 0.0017 * 0.010;
  EXPECT_NEAR(bound.by(100, sweep_rate), 0.748, 0.002);
  EXPECT_NEAR(bound.by(220, sweep_rate), 0.952, 0.002);
  EXPECT_EQ(bound.by(0, sweep_rate), 0);
}

TEST(OptimalSearchBound, AMixturesRegionsAgreeWithTheClosedFormWhenItIsOneGaussian) {
  // Two identical components: the same density, estimated from its highest-density regions.
  learn::GaussianMixture twice;
  twice.components = {component(0.5, 0, 0.01), component(0.5, 0, 0.01)};
  learn::GaussianMixture once;
  once.components = {component(1, 0, 0.01)};
  const OptimalSearchBound regions = OptimalSearchBound::of_mixture(twice, 3);
  const OptimalSearchBound exact = OptimalSearchBound::of_mixture(once);
  for (double area : {1e-5, 1e-4, 3e-4, 1e-3, 3e-3})
    EXPECT_NEAR(regions.mass_within(area), exact.mass_within(area), 0.02) << area;
  // Two separated modes: the best region of the area of the denser mode's 1 - e^-5 ellipse
  // holds at least what that ellipse does (it shares the area between the modes), and the
  // whole plane all of it.
  learn::GaussianMixture two;
  two.components = {component(0.7, -0.05, 0.005), component(0.3, 0.05, 0.005)};
  const OptimalSearchBound modes = OptimalSearchBound::of_mixture(two, 3);
  const double ellipse = 2 * M_PI * 0.005 * 0.005 * 5;
  EXPECT_GT(modes.mass_within(ellipse), 0.7 * (1 - std::exp(-5.0)) - 0.02);
  EXPECT_LT(modes.mass_within(ellipse), 0.7 * (1 - std::exp(-5.0)) + 0.3);
  EXPECT_LE(modes.mass_within(1), 1.0);
  EXPECT_GT(modes.mass_within(1), 0.99);
}

TEST(OptimalSearchBound, ADiscIsFoundInProportionToTheAreaSwept) {
  const OptimalSearchBound disc = OptimalSearchBound::of_disc(0.015);
  const double area = M_PI * 0.015 * 0.015;
  EXPECT_NEAR(disc.mass_within(area / 4), 0.25, 1e-12);
  EXPECT_EQ(disc.mass_within(2 * area), 1.0);
  EXPECT_THROW(OptimalSearchBound::of_disc(0), InputError);
  learn::GaussianMixture line;
  line.components = {component(1, 0, 0.01)};
  line.components[0].covariance(1, 1) = 0;  // never moved in y: no area
  EXPECT_THROW(OptimalSearchBound::of_mixture(line), InputError);
}

}  // namespace
}  // namespace seek::plan
