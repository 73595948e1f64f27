#pragma once
// A learned search skill: the exploration distribution, the dynamics model and the timing of
// the demonstrators, with coordinate names, provenance and a content-hash id.

#include <cstdint>
#include <string>
#include <vector>

#include "services/base/channel.h"
#include "services/planner/learn/gaussian.h"

namespace seek::learn {

// Where the demonstrator searched, over Skill::motion in the search frame.
struct ExplorationDistribution {
  GaussianMixture mixture;
  std::vector<Channel> degenerate;  // never moved: zero variance, plans keep them at 0
  bool selected_by_bic = false;
  std::vector<double> bic;       // of K = 1, 2, ... when selected by BIC
  double effective_samples = 0;  // independent samples the BIC counted (autocorrelation)
};

// Joint mixture over [velocity of each motion coordinate (per s), action wrench a = -measured].
struct DynamicsModel {
  GaussianMixture joint;
  bool empty() const { return joint.components.empty(); }
};

// Speeds in the scaled motion space (m/s; rotations times the rotation length scale).
struct TimingStatistics {
  double sample_period = 0;
  double speed_mean = 0;
  double speed_std = 0;
  double speed_median = 0;
  double speed_p10 = 0;
  double speed_p90 = 0;
  double moving_speed_median = 0;
  double duration_mean = 0;
  double path_length_mean = 0;
};

// The press the demonstrators used: the surface's reaction fz while in contact, on the surface
// and once the tool had dipped into the hole's edge (the harder press a person gives when they
// feel the hole). 0: not measured (no fz channel, or no such samples).
struct PressStatistics {
  double search = 0;  // N, median fz in contact at the surface
  double seat = 0;    // N, median fz in contact kDippedDepth or more below it
  std::uint32_t seat_samples = 0;
};
inline constexpr double kContactForce = 1.0;    // N of fz that is contact
inline constexpr double kDippedDepth = 0.0002;  // m below a demonstration's surface: dipped

struct DemonstrationSummary {
  std::string name;
  std::uint32_t samples = 0;
  double duration = 0;
  bool resampled = false;
  std::string content_hash;
};

// How many mixture components: a fixed count, or the BIC's choice among 1..max_count.
struct ComponentCount {
  bool automatic = false;
  int count = 1;
  int max_count = 5;

  // "1", "K" or "auto"; throws InputError naming `option`.
  static ComponentCount parse(const std::string& text, const std::string& option);
  std::string to_string() const;
};

struct FitSettings {
  ComponentCount components;
  int dynamics_components = 1;
  double regularisation = 1e-6;  // relative to each coordinate's variance
  int em_restarts = 3;
  std::uint64_t seed = 0;
  double resample_period = 0;  // s; 0: resample only irregular demonstrations, at their median
};

// What a refined skill was learned from (skill.proto Evidence).
struct Evidence {
  std::uint32_t outcomes = 0;         // trial records offered
  std::uint32_t found_positions = 0;  // successes with a found position: the update's data
  std::uint32_t misses = 0;           // trials that ran their plans out, folded in as misses
  double weight = 0;                  // their total weight (with the misses') after forgetting
  double prior_strength = 0;
  double half_life = 0;  // found positions; 0: nothing forgotten
  std::string outcomes_hash;
  double newest_finished_at = 0;
};

// Where a refined version came from; generation 0 (no lineage) for a skill fitted from
// demonstrations.
struct Lineage {
  std::string family;
  std::uint32_t generation = 0;
  std::string parent_id;
  std::string prior_id;
  GaussianMixture prior;  // the demonstrations' exploration: every refinement starts from it
  Evidence evidence;
};

// Bumped whenever fitting changes what it computes from the same demonstrations.
// 2: the press (PressStatistics) is measured.
inline constexpr std::uint32_t kFitAlgorithmVersion = 2;

struct Skill {
  std::string id;  // content hash of everything else, assigned where the skill is serialised
  std::vector<Channel> motion;
  std::vector<Channel> wrench;
  double rotation_length_scale = 0.01;  // m/rad
  ExplorationDistribution exploration;
  DynamicsModel dynamics;
  TimingStatistics timing;
  PressStatistics press;
  std::vector<DemonstrationSummary> demonstrations;
  FitSettings settings;
  std::uint32_t fit_algorithm_version = kFitAlgorithmVersion;
  Lineage lineage;  // generation 0: fitted from demonstrations

  // Per motion coordinate: 1 for translations, rotation_length_scale for rotations.
  Eigen::VectorXd length_scales() const;
};

}  // namespace seek::learn
