#include "services/planner/plan/savitzky_golay.h"

#include <Eigen/QR>

#include "services/base/error.h"

namespace seek::plan {
namespace {

// Vandermonde matrix V(i, p) = x_i^p.
Eigen::MatrixXd vandermonde(const Eigen::VectorXd& x, int order) {
  Eigen::MatrixXd v(x.size(), order + 1);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    double power = 1;
    for (int p = 0; p <= order; ++p) {
      v(i, p) = power;
      power *= x[i];
    }
  }
  return v;
}

// E such that E * y evaluates, at `at`, the least-squares polynomial through (0..w-1, y).
Eigen::MatrixXd edge_projection(int window, int order, const Eigen::VectorXd& at) {
  const Eigen::MatrixXd fit = vandermonde(Eigen::VectorXd::LinSpaced(window, 0, window - 1), order);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(fit);
  // pinv(fit) = R^-1 Q^T (fit has full column rank: order < window).
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(window, order + 1);
  const Eigen::MatrixXd r =
      qr.matrixQR().topLeftCorner(order + 1, order + 1).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd pseudo_inverse = r.triangularView<Eigen::Upper>().solve(q.transpose());
  return vandermonde(at, order) * pseudo_inverse;
}

// Sample index `i` (possibly outside [0, n)) under a padding mode; -1 for a zero pad.
Eigen::Index padded_index(Eigen::Index i, Eigen::Index n, SmoothingEdge edge) {
  if (i >= 0 && i < n) return i;
  switch (edge) {
    case SmoothingEdge::kMirror:
      return i < 0 ? -i : 2 * (n - 1) - i;
    case SmoothingEdge::kNearest:
      return i < 0 ? 0 : n - 1;
    default:
      return -1;
  }
}

}  // namespace

void validate_savitzky_golay(int window, int order, Eigen::Index samples, const std::string& what) {
  if (window < 1 || window % 2 == 0) {
    throw InputError(what, "window " + std::to_string(window) +
                               " must be a positive odd number of points (1 = no smoothing)");
  }
  if (window > 1 && (order < 0 || order >= window)) {
    throw InputError(what, "polynomial order " + std::to_string(order) + " must be in 0.." +
                               std::to_string(window - 1) + " for a window of " +
                               std::to_string(window));
  }
  if (window > samples) {
    throw InputError(what, "window " + std::to_string(window) + " is longer than the " +
                               std::to_string(samples) + " points it smooths");
  }
}

Eigen::VectorXd savitzky_golay_weights(int window, int order) {
  const int half = window / 2;
  // The polynomial's value at the centre: row `half` of the projection onto degree <= order.
  Eigen::VectorXd at(1);
  at[0] = half;
  return edge_projection(window, order, at).row(0).transpose();
}

Eigen::MatrixXd savitzky_golay(const Eigen::MatrixXd& samples, int window, int order,
                               SmoothingEdge edge) {
  validate_savitzky_golay(window, order, samples.rows(), "smoothing");
  if (window == 1) return samples;  // no smoothing, whatever the order
  const Eigen::Index n = samples.rows();
  const int half = window / 2;
  const Eigen::VectorXd weights = savitzky_golay_weights(window, order);
  const SmoothingEdge padding = edge == SmoothingEdge::kInterp ? SmoothingEdge::kConstant : edge;

  Eigen::MatrixXd out(n, samples.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index c = 0; c < samples.cols(); ++c) {
      double sum = 0;
      for (int w = 0; w < window; ++w) {
        const Eigen::Index j = padded_index(i - half + w, n, padding);
        if (j >= 0) sum += weights[w] * samples(j, c);
      }
      out(i, c) = sum;
    }
  }
  if (edge == SmoothingEdge::kInterp) {
    const Eigen::MatrixXd head =
        edge_projection(window, order, Eigen::VectorXd::LinSpaced(half, 0, half - 1));
    const Eigen::MatrixXd tail =
        edge_projection(window, order, Eigen::VectorXd::LinSpaced(half, window - half, window - 1));
    out.topRows(half) = head * samples.topRows(window);
    out.bottomRows(half) = tail * samples.bottomRows(window);
  }
  return out;
}

}  // namespace seek::plan
