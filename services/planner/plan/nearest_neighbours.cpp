#include "services/planner/plan/nearest_neighbours.h"

#include <algorithm>
#include <nanoflann.hpp>

namespace seek::plan {

NeighbourLists nearest_neighbours(const Eigen::MatrixXd& points, int k) {
  const auto n = static_cast<int>(points.rows());
  NeighbourLists lists;
  lists.k = std::max(0, std::min(k, n - 1));
  lists.neighbours.resize(static_cast<size_t>(n) * static_cast<size_t>(lists.k));
  if (lists.k == 0) return lists;

  using Tree =
      nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixXd, -1, nanoflann::metric_L2_Simple>;
  const Tree tree(static_cast<Tree::Dimension>(points.cols()), std::cref(points), 10);
  const auto wanted = static_cast<size_t>(lists.k + 1);  // the point itself comes back too
  std::vector<Eigen::Index> indices(wanted);
  std::vector<double> distances(wanted);
  std::vector<std::pair<double, int>> found;
  Eigen::VectorXd query(points.cols());
  for (int i = 0; i < n; ++i) {
    query = points.row(i).transpose();
    tree.query(query.data(), wanted, indices.data(), distances.data());
    found.clear();
    for (size_t r = 0; r < wanted; ++r) {
      if (indices[r] != i) found.emplace_back(distances[r], static_cast<int>(indices[r]));
    }
    std::sort(found.begin(), found.end());
    for (int r = 0; r < lists.k; ++r) {
      lists.neighbours[static_cast<size_t>(i) * static_cast<size_t>(lists.k) +
                       static_cast<size_t>(r)] = found[static_cast<size_t>(r)].second;
    }
  }
  return lists;
}

}  // namespace seek::plan
