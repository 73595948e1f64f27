#pragma once
// The geometric search paths of every planner, before time parameterisation: TSHIX (paper
// Sec. III-B-1), coverage at a sweep width, and the comparison baselines, a spiral and a random
// walk.

#include <Eigen/Core>
#include <array>
#include <string>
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

// The plane a planar search sweeps: the skill's first two translations that move (InputError
// naming `planner` if it has fewer).
std::array<Eigen::Index, 2> search_plane(const learn::Skill& skill, const std::string& planner);

// The skill's exploration distribution in that plane, by its moments (a mixture's overall
// mean and covariance): centre, major axis and the standard deviations along both axes.
struct PlaneEllipse {
  std::array<Eigen::Index, 2> plane{};
  Eigen::VectorXd mean;  // of every motion coordinate
  Eigen::Vector2d centre;
  Eigen::Vector2d major;  // unit
  double sigma_major = 0, sigma_minor = 0;
};
PlaneEllipse plane_ellipse(const learn::Skill& skill, const std::string& planner);
// The Mahalanobis radius of a 2-D Gaussian's ellipse holding `mass`: sqrt(-2 ln(1 - mass)).
double mahalanobis_radius_of_mass(double mass);

// TSHIX at the density a sweep width needs: the sample count whose shortest tour sweeps, at
// spacing `sweep_width`, the area of the distribution's ellipse holding kTshixSweepMass.
inline constexpr double kTshixSweepMass = 0.9;
int tshix_samples_for_sweep_width(const learn::Skill& skill, double sweep_width);

// Coverage: from `start` to the distribution's centre, then a spiral of stadiums (offset curves
// of a segment along the major axis) one sweep width apart, outwards until the stadium holds
// the ellipse of options.mass: the mass swept grows as fast as the path does. Coordinates out of
// the plane are held at the distribution's mean.
GeometricPath coverage_path(const learn::Skill& skill, const CoverageOptions& options,
                            const Eigen::VectorXd& start, double sweep_width);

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
