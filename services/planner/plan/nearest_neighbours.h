#pragma once
// k-nearest-neighbour lists (k-d tree, nanoflann), the candidate lists of local search.

#include <Eigen/Core>
#include <vector>

namespace seek::plan {

// For every row of `points`, the indices of its k nearest other rows (k capped at n - 1),
// nearest first, ties broken by the smaller index. Flat: neighbours[i * k + r].
struct NeighbourLists {
  int k = 0;
  std::vector<int> neighbours;
  const int* of(int i) const {
    return neighbours.data() + static_cast<size_t>(i) * static_cast<size_t>(k);
  }
};

NeighbourLists nearest_neighbours(const Eigen::MatrixXd& points, int k);

}  // namespace seek::plan
