#include "services/planner/plan/density.h"

#include <cmath>

#include "services/base/error.h"

namespace seek::plan {

Eigen::Index DensityGrid::size() const {
  Eigen::Index n = cells.empty() ? 0 : 1;
  for (int c : cells) n *= c;
  return n;
}

double DensityGrid::cell_width(Eigen::Index i) const {
  return (upper[i] - lower[i]) / cells[static_cast<std::size_t>(i)];
}

Eigen::VectorXd DensityGrid::centre(Eigen::Index flat) const {
  const auto d = static_cast<Eigen::Index>(cells.size());
  Eigen::VectorXd x(d);
  for (Eigen::Index i = d - 1; i >= 0; --i) {
    const int c = cells[static_cast<std::size_t>(i)];
    const auto index = static_cast<double>(flat % c);
    flat /= c;
    x[i] = lower[i] + (index + 0.5) * cell_width(i);
  }
  return x;
}

void validate_density(const learn::Skill& skill, const SearchDensity& density,
                      const std::string& path) {
  const auto d = static_cast<Eigen::Index>(skill.motion.size());
  std::vector<bool> degenerate(skill.motion.size(), false);
  for (std::size_t j = 0; j < skill.motion.size(); ++j) {
    for (Channel c : skill.exploration.degenerate)
      degenerate[j] = degenerate[j] || c == skill.motion[j];
  }
  auto expect_dimension = [&](Eigen::Index n, const std::string& field) {
    if (n != d) {
      throw InputError(path + field, "has " + std::to_string(n) + " coordinates; expected " +
                                         std::to_string(d) + " (the skill's motion)");
    }
  };
  switch (density.kind) {
    case SearchDensity::Kind::kSkill:
      return;
    case SearchDensity::Kind::kMixture: {
      const learn::GaussianMixture& m = density.mixture;
      if (m.components.size() > kMaxDensityComponents) {
        throw LimitError(path + ".mixture.components",
                         "above the limit of " + std::to_string(kMaxDensityComponents));
      }
      expect_dimension(m.dimension(), ".mixture.components[0].mean");
      for (std::size_t k = 0; k < m.components.size(); ++k) {
        for (std::size_t j = 0; j < degenerate.size(); ++j) {
          const auto jj = static_cast<Eigen::Index>(j);
          if (degenerate[j] && (m.components[k].mean[jj] != 0 ||
                                m.components[k].covariance.row(jj).cwiseAbs().maxCoeff() != 0)) {
            throw InputError(path + ".mixture.components[" + std::to_string(k) + "]",
                             "moves along " + std::string(channel_name(skill.motion[j])) +
                                 ", which the skill never moved (mean and variance must be 0)");
          }
        }
      }
      return;
    }
    case SearchDensity::Kind::kGrid: {
      const DensityGrid& g = density.grid;
      const std::string at = path + ".grid";
      expect_dimension(static_cast<Eigen::Index>(g.cells.size()), ".grid.cells");
      expect_dimension(g.lower.size(), ".grid.lower");
      expect_dimension(g.upper.size(), ".grid.upper");
      double cells = 1;
      for (std::size_t j = 0; j < g.cells.size(); ++j) {
        const std::string c = "[" + std::to_string(j) + "]";
        const auto jj = static_cast<Eigen::Index>(j);
        if (g.cells[j] < 1) throw InputError(at + ".cells" + c, "must be at least 1");
        cells *= g.cells[j];
        if (!std::isfinite(g.lower[jj]) || !std::isfinite(g.upper[jj]) || g.upper[jj] < g.lower[jj])
          throw InputError(at + ".upper" + c, "must be finite and not below lower" + c);
        if (g.upper[jj] == g.lower[jj] && g.cells[j] != 1)
          throw InputError(at + ".cells" + c,
                           "a coordinate held at one value (lower == upper) "
                           "has one cell");
        if (degenerate[j] && (g.cells[j] != 1 || g.lower[jj] != 0 || g.upper[jj] != 0))
          throw InputError(at + ".cells" + c,
                           std::string(channel_name(skill.motion[j])) +
                               " is degenerate in the skill: hold it at 0 with one cell");
      }
      if (cells > static_cast<double>(kMaxDensityCells)) {
        throw LimitError(at + ".cells", std::to_string(static_cast<long long>(cells)) +
                                            " cells are above the limit of " +
                                            std::to_string(kMaxDensityCells));
      }
      if (g.mass.size() != g.size()) {
        throw InputError(at + ".mass", "has " + std::to_string(g.mass.size()) +
                                           " values; expected " + std::to_string(g.size()) +
                                           " (one per cell)");
      }
      double sum = 0;
      for (Eigen::Index i = 0; i < g.mass.size(); ++i) {
        if (!std::isfinite(g.mass[i]) || g.mass[i] < 0)
          throw InputError(at + ".mass[" + std::to_string(i) + "]", "must be finite and >= 0");
        sum += g.mass[i];
      }
      if (std::abs(sum - 1) > 1e-6)
        throw InputError(at + ".mass", "sums to " + std::to_string(sum) + "; expected 1");
      return;
    }
  }
}

learn::GaussianMixture grid_mixture(const DensityGrid& grid) {
  const auto d = static_cast<Eigen::Index>(grid.cells.size());
  Eigen::VectorXd variance(d);
  for (Eigen::Index i = 0; i < d; ++i) variance[i] = std::pow(grid.cell_width(i), 2) / 12;
  learn::GaussianMixture out;
  double total = 0;
  for (Eigen::Index i = 0; i < grid.mass.size(); ++i) total += grid.mass[i];
  for (Eigen::Index i = 0; i < grid.mass.size(); ++i) {
    if (grid.mass[i] <= 0) continue;
    out.components.push_back({grid.mass[i] / total, grid.centre(i), variance.asDiagonal()});
  }
  return out;
}

learn::GaussianMixture search_mixture(const learn::Skill& skill, const SearchDensity& density) {
  switch (density.kind) {
    case SearchDensity::Kind::kMixture:
      return density.mixture;
    case SearchDensity::Kind::kGrid:
      return grid_mixture(density.grid);
    case SearchDensity::Kind::kSkill:
      break;
  }
  return skill.exploration.mixture;
}

}  // namespace seek::plan
