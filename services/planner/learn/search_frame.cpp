#include "services/planner/learn/search_frame.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "services/base/error.h"

namespace seek::learn {

Demonstration unwrap_rotations(Demonstration demo) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  for (size_t c = 0; c < demo.channels.size(); ++c) {
    if (!is_rotation(demo.channels[c])) continue;
    auto column = demo.values.col(static_cast<Eigen::Index>(c));
    double offset = 0;
    double previous = column[0];
    for (Eigen::Index i = 1; i < column.size(); ++i) {
      const double raw = column[i];
      const double step = raw - previous;
      if (std::fabs(step) > std::numbers::pi) offset -= kTwoPi * std::round(step / kTwoPi);
      previous = raw;
      column[i] = raw + offset;
    }
  }
  return demo;
}

Demonstration to_search_frame(const Demonstration& demo) {
  Demonstration out = demo;
  const Eigen::RowVectorXd first = demo.values.row(0);

  // Translations and rotations relative to the first pose.
  for (size_t c = 0; c < demo.channels.size(); ++c) {
    if (is_pose(demo.channels[c])) {
      out.values.col(static_cast<Eigen::Index>(c)).array() -= first[static_cast<Eigen::Index>(c)];
    }
  }

  // Rotate x-y vectors (translation, force, torque) into the start's frame about z.
  const std::optional<Eigen::Index> rz = demo.column(Channel::kRz);
  if (!rz) return out;
  const double c = std::cos(first[*rz]);
  const double s = std::sin(first[*rz]);
  auto rotate_pair = [&](Channel a, Channel b) {
    const std::optional<Eigen::Index> ia = demo.column(a);
    const std::optional<Eigen::Index> ib = demo.column(b);
    if (!ia && !ib) return;
    for (Eigen::Index i = 0; i < out.samples(); ++i) {
      const double va = ia ? out.values(i, *ia) : 0.0;
      const double vb = ib ? out.values(i, *ib) : 0.0;
      // Rz(-rz0) [va vb]^T
      if (ia) out.values(i, *ia) = c * va + s * vb;
      if (ib) out.values(i, *ib) = -s * va + c * vb;
    }
  };
  rotate_pair(Channel::kX, Channel::kY);
  rotate_pair(Channel::kFx, Channel::kFy);
  rotate_pair(Channel::kTx, Channel::kTy);
  return out;
}

double median_period(const Demonstration& demo) {
  SEEK_CHECK(demo.samples() >= 2);
  std::vector<double> periods(static_cast<size_t>(demo.samples() - 1));
  for (Eigen::Index i = 0; i + 1 < demo.samples(); ++i) {
    periods[static_cast<size_t>(i)] = demo.t[i + 1] - demo.t[i];
  }
  const auto middle = periods.begin() + static_cast<std::ptrdiff_t>(periods.size() / 2);
  std::nth_element(periods.begin(), middle, periods.end());
  return *middle;
}

bool has_irregular_period(const Demonstration& demo, double tolerance) {
  const double median = median_period(demo);
  for (Eigen::Index i = 0; i + 1 < demo.samples(); ++i) {
    if (std::fabs(demo.t[i + 1] - demo.t[i] - median) > tolerance * median) return true;
  }
  return false;
}

Demonstration resample_uniform(const Demonstration& demo, double period) {
  SEEK_CHECK(period > 0 && demo.samples() >= 2);
  const double t0 = demo.t[0];
  const double duration = demo.t[demo.samples() - 1] - t0;
  // A small slack so that a last sample exactly on the grid is kept despite rounding.
  const auto count = static_cast<Eigen::Index>(std::floor(duration / period + 1e-9)) + 1;
  Demonstration out = demo;
  out.t.resize(count);
  out.values.resize(count, demo.values.cols());
  Eigen::Index segment = 0;
  for (Eigen::Index i = 0; i < count; ++i) {
    const double t = std::min(t0 + static_cast<double>(i) * period, demo.t[demo.samples() - 1]);
    while (segment + 2 < demo.samples() && demo.t[segment + 1] < t) ++segment;
    const double span = demo.t[segment + 1] - demo.t[segment];
    const double alpha = std::clamp((t - demo.t[segment]) / span, 0.0, 1.0);
    out.t[i] = t0 + static_cast<double>(i) * period;
    out.values.row(i) =
        (1 - alpha) * demo.values.row(segment) + alpha * demo.values.row(segment + 1);
  }
  return out;
}

}  // namespace seek::learn
