#pragma once
// What a plan searches: the skill's exploration distribution, or a density given with the
// request (plan.proto SearchDensity): a Gaussian mixture, or mass on a grid such as the
// posterior after an unsuccessful search (continuation.h).
//
// A grid is planned as the mixture of its cells: each cell with mass is a Gaussian at the
// cell's centre with the variance of a uniform cell, h^2 / 12 per coordinate. TSHIX samples
// it and the ergodic planners take its Fourier coefficients in closed form, as for any mixture.

#include <Eigen/Core>
#include <vector>

#include "services/planner/learn/gaussian.h"
#include "services/planner/learn/skill.h"

namespace seek::plan {

// Limits (LimitError beyond them).
inline constexpr Eigen::Index kMaxDensityCells = 16384;
inline constexpr std::size_t kMaxDensityComponents = 16384;
// TSHIX's coverage-matched sampling squares the mixture: K^2 components.
inline constexpr std::size_t kMaxSquaredComponents = 64;

// Mass on a regular grid over the motion coordinates; mass row-major, the last coordinate
// fastest. A coordinate with one cell and lower == upper is held at that value.
struct DensityGrid {
  Eigen::VectorXd lower, upper;
  std::vector<int> cells;
  Eigen::VectorXd mass;

  Eigen::Index size() const;  // product of cells
  Eigen::VectorXd centre(Eigen::Index flat) const;
  double cell_width(Eigen::Index coordinate) const;
};

struct SearchDensity {
  enum class Kind { kSkill, kMixture, kGrid };
  Kind kind = Kind::kSkill;
  learn::GaussianMixture mixture;  // kMixture
  DensityGrid grid;                // kGrid
};

// Checks a density against the skill: its dimension, degenerate coordinates held at 0, mass and
// weights. `path` names the field ("options.density"). Throws InputError or LimitError.
void validate_density(const learn::Skill& skill, const SearchDensity& density,
                      const std::string& path);

// The mixture a plan searches (the skill's exploration for kSkill).
learn::GaussianMixture search_mixture(const learn::Skill& skill, const SearchDensity& density);

// The grid's cells as a mixture (cells without mass are left out).
learn::GaussianMixture grid_mixture(const DensityGrid& grid);

}  // namespace seek::plan
