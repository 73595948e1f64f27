#pragma once
// The shortest open itinerary from a fixed start through every point: a fixed-start open
// travelling-salesman path (Hamiltonian path), solved by local search.
//
// Nearest-neighbour start; 2-opt and Or-opt (segments of 1-3 points, either orientation) on
// k-nearest candidate lists with don't-look bits; then iterated local search: segment-swap kicks
// (the path form of the double bridge) within a window, repaired by local search, kept when
// shorter. The free end is handled natively (the suffix-reversal move). Budgets count kicks,
// never seconds, so the result is the same on every machine.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "services/planner/plan/cancellation.h"

namespace seek::plan {

struct ItineraryOptions {
  int neighbours = 10;   // candidate list length
  int kicks = 0;         // iterated local search kicks; 0 = local search only
  int kick_window = 30;  // longest segment a kick moves, in path positions
  std::uint64_t seed = 0;
};

struct Itinerary {
  std::vector<int> order;  // indices into the points, in visit order (the start is not listed)
  double length = 0;       // start -> order[0] -> ... -> order.back()
};

// points: one per row, in the metric of the search (rotations already scaled to length).
Itinerary shortest_open_itinerary(const Eigen::MatrixXd& points, const Eigen::VectorXd& start,
                                  const ItineraryOptions& options,
                                  const CancellationCheck& cancelled = {});

// The length of visiting `order` from `start`.
double itinerary_length(const Eigen::MatrixXd& points, const Eigen::VectorXd& start,
                        const std::vector<int>& order);

// The default kick budget for n points.
int default_kicks(int points);

}  // namespace seek::plan
