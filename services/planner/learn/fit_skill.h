#pragma once
// Demonstrations -> Skill (paper Sec. III-A and III-C).

#include <vector>

#include "services/demonstration/demonstration.h"
#include "services/planner/learn/skill.h"

namespace seek::learn {

struct FitOptions {
  std::vector<Channel> motion;          // the search coordinates, e.g. x, y (paper 2-D) or x, y, rz
  std::vector<Channel> wrench;          // the feed-forward wrench components; may be empty
  double rotation_length_scale = 0.01;  // m/rad
  FitSettings settings;
};

// Standard deviations at or below which a motion coordinate counts as never moved.
inline constexpr double kDegenerateTranslationStd = 1e-6;  // m
inline constexpr double kDegenerateRotationStd = 1e-6;     // rad

// A demonstration as learning sees it: rotations unwrapped, in the search frame, and on a
// uniform period (settings.resample_period, or its own median if its period is irregular).
Demonstration prepare_demonstration(const Demonstration& demo, const FitSettings& settings,
                                    bool* resampled = nullptr);

// Fits the exploration distribution over all samples of all demonstrations, the dynamics over
// (velocity, -wrench) of every step, and the timing. Throws InputError for bad options, a
// missing channel, or invalid demonstrations. The returned skill's id is empty: it is assigned
// where the skill is serialised (the content hash of its message).
Skill fit_skill(const std::vector<Demonstration>& demonstrations, const FitOptions& options);

}  // namespace seek::learn
