#include "services/planner/convert/refine_convert.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "services/base/content_hash.h"
#include "services/base/error.h"
#include "services/planner/convert/skill_convert.h"

namespace seek::convert {

v1::Skill refine(const v1::RefineRequest& request) {
  if (!request.has_skill()) throw InputError("skill", "is missing: send the version to refine");
  const learn::Skill skill = from_proto(request.skill(), "skill");
  if (request.outcomes_size() > kMaxRefineOutcomes) {
    throw LimitError("outcomes", std::to_string(request.outcomes_size()) +
                                     " are above the limit of " +
                                     std::to_string(kMaxRefineOutcomes));
  }
  const v1::RefineOptions& o = request.options();
  learn::RefineSettings settings;
  if (o.prior_strength() != 0) settings.prior_strength = o.prior_strength();
  if (!std::isfinite(settings.prior_strength) || !(settings.prior_strength > 0))
    throw InputError("options.prior_strength", "must be a positive number of found positions");
  if (o.half_life() != 0) settings.half_life = o.half_life();
  if (!std::isfinite(settings.half_life))
    throw InputError("options.half_life", "must be finite (negative: nothing is forgotten)");

  // Oldest first, so that forgetting weighs the newest most.
  const auto d = static_cast<int>(skill.motion.size());
  std::vector<int> order(static_cast<std::size_t>(request.outcomes_size()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const v1::TrialRecord& x = request.outcomes(a);
    const v1::TrialRecord& y = request.outcomes(b);
    return x.finished_at() != y.finished_at() ? x.finished_at() < y.finished_at()
                                              : x.trial_id() < y.trial_id();
  });
  learn::Evidence evidence;
  evidence.outcomes = static_cast<std::uint32_t>(request.outcomes_size());
  std::vector<int> found;
  std::string hashed;
  for (int i : order) {
    const v1::TrialRecord& r = request.outcomes(i);
    const std::string at = "outcomes[" + std::to_string(i) + "]";
    if (!std::isfinite(r.finished_at())) throw InputError(at + ".finished_at", "must be finite");
    evidence.newest_finished_at = std::max(evidence.newest_finished_at, r.finished_at());
    hashed += r.trial_id();
    hashed += '\n';
    if (r.found_position_size() == 0) continue;
    if (!r.success())
      throw InputError(at + ".found_position", "only a successful trial found the hole");
    if (r.found_position_size() != d) {
      throw InputError(at + ".found_position", "has " + std::to_string(r.found_position_size()) +
                                                   " values; expected " + std::to_string(d) +
                                                   " (the skill's motion coordinates)");
    }
    for (int j = 0; j < d; ++j) {
      if (!std::isfinite(r.found_position(j)))
        throw InputError(at + ".found_position[" + std::to_string(j) + "]", "must be finite");
      char bytes[sizeof(double)];
      const double v = r.found_position(j);
      std::memcpy(bytes, &v, sizeof v);
      hashed.append(bytes, sizeof bytes);
    }
    found.push_back(i);
  }
  Eigen::MatrixXd positions(static_cast<Eigen::Index>(found.size()), d);
  for (std::size_t n = 0; n < found.size(); ++n) {
    for (int j = 0; j < d; ++j)
      positions(static_cast<Eigen::Index>(n), j) = request.outcomes(found[n]).found_position(j);
  }
  evidence.outcomes_hash = sha256_hex(hashed, 16);
  return to_proto(learn::refine_skill(skill, positions, evidence, settings, o.family()));
}

}  // namespace seek::convert
