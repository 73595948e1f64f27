#include "services/planner/plan/itinerary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "services/base/random.h"

namespace seek::plan {
namespace {

Eigen::MatrixXd uniform_points(Random& random, int n, int d) {
  Eigen::MatrixXd p(n, d);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < d; ++j) p(i, j) = random.uniform();
  }
  return p;
}

// Held-Karp: the optimal open path from `start` through all points (n <= 12).
double optimal_open_path(const Eigen::MatrixXd& points, const Eigen::VectorXd& start) {
  const int n = static_cast<int>(points.rows());
  const int full = 1 << n;
  std::vector<double> best(static_cast<size_t>(full) * n, std::numeric_limits<double>::infinity());
  auto at = [&](int mask, int j) -> double& { return best[static_cast<size_t>(mask) * n + j]; };
  for (int j = 0; j < n; ++j) at(1 << j, j) = (points.row(j).transpose() - start).norm();
  for (int mask = 1; mask < full; ++mask) {
    for (int j = 0; j < n; ++j) {
      if (!(mask & (1 << j)) || !std::isfinite(at(mask, j))) continue;
      for (int k = 0; k < n; ++k) {
        if (mask & (1 << k)) continue;
        double& next = at(mask | (1 << k), k);
        next = std::min(next, at(mask, j) + (points.row(j) - points.row(k)).norm());
      }
    }
  }
  double result = std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j) result = std::min(result, at(full - 1, j));
  return result;
}

// Greedy nearest neighbour from the start: what the solver starts from.
double nearest_neighbour_length(const Eigen::MatrixXd& points, const Eigen::VectorXd& start) {
  std::vector<bool> used(static_cast<size_t>(points.rows()), false);
  Eigen::VectorXd at = start;
  double length = 0;
  for (Eigen::Index step = 0; step < points.rows(); ++step) {
    Eigen::Index best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const double d = (points.row(i).transpose() - at).norm();
      if (!used[static_cast<size_t>(i)] && d < best_distance) {
        best_distance = d;
        best = i;
      }
    }
    used[static_cast<size_t>(best)] = true;
    length += best_distance;
    at = points.row(best).transpose();
  }
  return length;
}

void expect_permutation(const Itinerary& it, int n) {
  std::vector<int> sorted = it.order;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(static_cast<int>(sorted.size()), n);
  for (int i = 0; i < n; ++i) EXPECT_EQ(sorted[static_cast<size_t>(i)], i);
}

TEST(Itinerary, OptimalOnSmallInstancesIn2DAnd3D) {
  Random random(1);
  ItineraryOptions options;
  options.kicks = 300;
  int optimal = 0, instances = 0;
  for (int d : {2, 3}) {
    for (int n = 4; n <= 10; ++n) {
      for (int repeat = 0; repeat < 6; ++repeat) {
        const Eigen::MatrixXd points = uniform_points(random, n, d);
        const Eigen::VectorXd start = Eigen::VectorXd::Constant(d, 0.5);
        const Itinerary it = shortest_open_itinerary(points, start, options);
        expect_permutation(it, n);
        const double best = optimal_open_path(points, start);
        EXPECT_GE(it.length, best - 1e-12);
        EXPECT_LT(it.length, best * 1.02) << "n=" << n << " d=" << d;
        optimal += it.length < best + 1e-9 ? 1 : 0;
        ++instances;
      }
    }
  }
  // Iterated local search finds the optimum of (almost) every small instance.
  EXPECT_GE(optimal, instances - 2) << optimal << " of " << instances;
}

TEST(Itinerary, NeverWorseThanItsNearestNeighbourStart) {
  Random random(2);
  for (int n : {20, 100, 400}) {
    const Eigen::MatrixXd points = uniform_points(random, n, 2);
    const Eigen::VectorXd start = Eigen::Vector2d(0.1, 0.9);
    const Itinerary local = shortest_open_itinerary(points, start, {});
    const Itinerary iterated = shortest_open_itinerary(points, start, {.kicks = 2000});
    EXPECT_LE(local.length, nearest_neighbour_length(points, start) + 1e-12);
    EXPECT_LE(iterated.length, local.length + 1e-12);
    EXPECT_NEAR(local.length, itinerary_length(points, start, local.order), 1e-9);
    EXPECT_NEAR(iterated.length, itinerary_length(points, start, iterated.order), 1e-9);
  }
}

TEST(Itinerary, IsDeterministicForASeed) {
  Random random(3);
  const Eigen::MatrixXd points = uniform_points(random, 300, 3);
  const ItineraryOptions options{.kicks = 500, .seed = 9};
  const Itinerary a = shortest_open_itinerary(points, Eigen::Vector3d::Zero(), options);
  const Itinerary b = shortest_open_itinerary(points, Eigen::Vector3d::Zero(), options);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.length, b.length);
}

TEST(Itinerary, HandlesDuplicateAndCollinearPoints) {
  Eigen::MatrixXd duplicates(30, 2);
  for (int i = 0; i < 30; ++i) duplicates.row(i) = Eigen::RowVector2d(i % 3, 0.0);
  const Itinerary a = shortest_open_itinerary(duplicates, Eigen::Vector2d(-1, 0), {.kicks = 200});
  expect_permutation(a, 30);
  EXPECT_NEAR(a.length, 3.0, 1e-12);  // -1 -> 0 -> 1 -> 2 along the line

  Eigen::MatrixXd line(50, 2);
  for (int i = 0; i < 50; ++i) line.row(i) = Eigen::RowVector2d(((i * 37) % 50) * 0.1, 0.0);
  const Itinerary b = shortest_open_itinerary(line, Eigen::Vector2d(0, 0), {.kicks = 200});
  EXPECT_NEAR(b.length, 4.9, 1e-9);
}

TEST(Itinerary, TinyInstances) {
  const Eigen::Vector2d start(0, 0);
  EXPECT_TRUE(shortest_open_itinerary(Eigen::MatrixXd(0, 2), start, {}).order.empty());
  Eigen::MatrixXd one(1, 2);
  one << 3, 4;
  EXPECT_EQ(shortest_open_itinerary(one, start, {}).length, 5.0);
  Eigen::MatrixXd two(2, 2);
  two << 2, 0, 1, 0;
  const Itinerary it2 = shortest_open_itinerary(two, start, {.kicks = 10});
  EXPECT_EQ(it2.order, (std::vector<int>{1, 0}));
  EXPECT_EQ(it2.length, 2.0);
  Eigen::MatrixXd three(3, 2);
  three << 0, 1, 0, 3, 0, 2;
  EXPECT_EQ(shortest_open_itinerary(three, start, {.kicks = 10}).order,
            (std::vector<int>{0, 2, 1}));
}

TEST(Itinerary, CancellationStopsTheSearch) {
  Random random(4);
  const Eigen::MatrixXd points = uniform_points(random, 200, 2);
  int calls = 0;
  const CancellationCheck cancel_soon = [&calls] { return ++calls > 2; };
  EXPECT_THROW(
      shortest_open_itinerary(points, Eigen::Vector2d::Zero(), {.kicks = 100000}, cancel_soon),
      CancelledError);
}

}  // namespace
}  // namespace seek::plan
