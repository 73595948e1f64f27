#pragma once
// The geometric search paths of every planner, before time parameterisation: TSHIX (paper
// Sec. III-B-1) and the comparison baselines, a spiral and a random walk.

#include <Eigen/Core>
#include <vector>

#include "services/base/random.h"
#include "services/planner/learn/skill.h"
#include "services/planner/plan/cancellation.h"
#include "services/planner/plan/search_plan.h"

namespace seek::plan {

struct GeometricPath {
  Eigen::MatrixXd path;         // one point per row, natural units, the first is the start
  double itinerary_length = 0;  // TSHIX: scaled length through the sampled points
  Eigen::MatrixXd points;       // TSHIX: the sampled points
  std::vector<int> order;       // TSHIX: their visit order
};

// Largest sample count TSHIX accepts.
inline constexpr int kMaxTshixSamples = 20000;

// Sample N points from the exploration distribution (or its square), find the shortest open
// itinerary from `start` through them (rotations scaled to length), optionally resample it by
// arc length, and smooth it with Savitzky-Golay. The smoothed path is pinned to the start by
// blending the start offset out over the first window (a raised cosine), so it neither jumps
// nor leaves the start.
GeometricPath tshix_path(const learn::Skill& skill, const TshixOptions& options,
                         const Eigen::VectorXd& start, std::uint64_t seed,
                         const CancellationCheck& cancelled = {});

// An Archimedean spiral from `start` in the skill's first two moving translations.
GeometricPath spiral_path(const learn::Skill& skill, const SpiralOptions& options,
                          const Eigen::VectorXd& start);

// A correlated random walk from `start`, kept inside the exploration distribution's 3-sigma
// ellipsoid by turning back towards its mean.
GeometricPath random_walk_path(const learn::Skill& skill, const RandomWalkOptions& options,
                               const Eigen::VectorXd& start, std::uint64_t seed,
                               const CancellationCheck& cancelled = {});

// The length (scaled) of the TSHIX itinerary of `samples` points for this seed: the default
// length of the baselines and of ergodic plans, as in the paper's comparison.
double reference_tshix_length(const learn::Skill& skill, int samples, const Eigen::VectorXd& start,
                              std::uint64_t seed, const CancellationCheck& cancelled = {});

}  // namespace seek::plan
