#pragma once
// The Bayesian continuation: where the hole can still be after a search that did not find it.
//
// The law. Let p(x) be the prior over the hole's position x in the search frame (the skill's
// exploration distribution). A pass of the peg whose closest approach to x is b, at speed v,
// catches the hole with probability P(b, v) (the contact cell's catch map, DetectionModel).
// Along the paths travelled so far, every maximal run of path segments that stays within the
// detection reach of x is one pass, with b its closest approach and v the speed there. Given no
// detection, the posterior is
//   p(x | not found) ∝ p(x) prod_passes (1 - P(b_pass(x), v_pass)).
// It is evaluated on a grid spanning the prior's mean +- `extent` standard deviations per
// moving coordinate (the mass outside, 0.05 % per coordinate at 3.5 sigma, is left out), each
// cell's mass the midpoint rule over subsamples^m points in it, and normalised. Passes are
// counted independently: a second pass over the same spot multiplies again, so repeating a
// path still lowers the belief there, as the catch map's repeated passes say it should.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "services/planner/learn/refine.h"
#include "services/planner/learn/skill.h"
#include "services/planner/plan/density.h"

namespace seek::plan {

// P(caught | b, v) on a table: bilinear in offset and speed, the speed clamped to the table's
// range, 0 from the largest offset on.
class DetectionModel {
 public:
  // offsets (m) and speeds (m/s) increasing; probability(speed, offset) in [0, 1].
  DetectionModel(std::vector<double> offsets, std::vector<double> speeds,
                 Eigen::MatrixXd probability);
  // seek-sim's catch map (services/records/catch_map_file.h): the cells for the force, cross
  // stiffness and tool angle nearest those given (angle: nearest 0) and the feed-forward given,
  // every direction's passes pooled. Throws InputError naming `source`, the line and column.
  static DetectionModel from_catch_map(std::string_view csv, const std::string& source,
                                       double force, double stiffness, bool feed_forward);

  double probability(double offset, double speed) const;
  double reach() const { return offsets_.back(); }
  const std::vector<double>& offsets() const { return offsets_; }
  const std::vector<double>& speeds() const { return speeds_; }
  const Eigen::MatrixXd& table() const { return probability_; }  // speeds x offsets

 private:
  std::vector<double> offsets_, speeds_;
  Eigen::MatrixXd probability_;
};

// A path the robot travelled: waypoints in the search frame, the skill's motion coordinates.
struct TravelledPath {
  Eigen::VectorXd t;
  Eigen::MatrixXd pose;
};

struct PosteriorGridOptions {
  int cells = 48;       // per moving coordinate
  int subsamples = 4;   // points per cell and coordinate
  double extent = 3.5;  // prior standard deviations each side of its mean
};

// The misses' quadrature in RefineSkill: 96 points per coordinate over +-3.5 sigma of the
// lineage's prior (0.8 mm apart for the peg's 10 mm prior, finer than the reflex's 1 mm catch).
inline constexpr PosteriorGridOptions kMissQuadrature{48, 2, 3.5};

struct Posterior {
  DensityGrid grid;
  // 1 - sum prior L over the grid: how likely the paths were to find the hole under the prior
  // (what the detection model predicts for them; a campaign's success rate checks it).
  double found_probability = 0;
};

// P(missed | hole at x) along travelled paths: the product over their passes near x. The
// paths' segments are bucketed by position, so that a point looks at nearby ones only.
class NonDetectionLikelihood {
 public:
  // `moving`: the coordinates (translations, 1 to 3) of the skill's `dimension` motion
  // coordinates that the distance is measured in. Throws InputError naming `at`[n] for a path
  // without a time and a pose of `dimension` coordinates per waypoint.
  NonDetectionLikelihood(std::vector<Eigen::Index> moving, Eigen::Index dimension,
                         const std::vector<TravelledPath>& travelled,
                         const DetectionModel& detection, const std::string& at = "travelled");
  ~NonDetectionLikelihood();
  NonDetectionLikelihood(NonDetectionLikelihood&&) noexcept;

  // x in the skill's motion coordinates.
  double operator()(const Eigen::VectorXd& x) const;

 private:
  struct Index;
  std::unique_ptr<Index> index_;
};

// The posterior over the hole's position after not finding it along `travelled`. The skill's
// moving coordinates must be translations (the catch map is a function of the lateral offset);
// throws InputError otherwise.
Posterior non_detection_posterior(const learn::Skill& skill, const learn::GaussianMixture& prior,
                                  const std::vector<TravelledPath>& travelled,
                                  const DetectionModel& detection,
                                  const PosteriorGridOptions& grid = {});

// Trials that missed, as the refinement's evidence (learn/refine.h): each miss's likelihood on
// the quadrature of the posterior's grid around `prior` (its subsample points, each with its
// share of a cell's volume). misses[j] is what trial j travelled, found_before[j] the found
// positions older than it. The same requirements and errors as non_detection_posterior.
learn::MissEvidence miss_evidence(const learn::Skill& skill, const learn::GaussianMixture& prior,
                                  const std::vector<std::vector<TravelledPath>>& misses,
                                  const std::vector<int>& found_before,
                                  const DetectionModel& detection,
                                  const PosteriorGridOptions& grid = {});

}  // namespace seek::plan
