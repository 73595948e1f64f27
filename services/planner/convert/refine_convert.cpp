#include "services/planner/convert/refine_convert.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>

#include "services/base/content_hash.h"
#include "services/base/error.h"
#include "services/planner/convert/plan_convert.h"
#include "services/planner/convert/skill_convert.h"
#include "services/planner/plan/continuation.h"
#include "services/planner/plan/planner.h"

namespace seek::convert {
namespace {

plan::DetectionModel detection_from_proto(const v1::DetectionTable& t) {
  const auto speeds = static_cast<Eigen::Index>(t.speeds_size());
  const auto offsets = static_cast<Eigen::Index>(t.offsets_size());
  if (t.probability_size() != speeds * offsets) {
    throw InputError("options.detection.probability",
                     "has " + std::to_string(t.probability_size()) + " values; expected " +
                         std::to_string(speeds * offsets) + " (one per speed and offset)");
  }
  Eigen::MatrixXd p(speeds, offsets);
  for (Eigen::Index i = 0; i < speeds; ++i)
    for (Eigen::Index j = 0; j < offsets; ++j)
      p(i, j) = t.probability(static_cast<int>(i * offsets + j));
  try {
    return plan::DetectionModel({t.offsets().begin(), t.offsets().end()},
                                {t.speeds().begin(), t.speeds().end()}, p);
  } catch (const InputError& e) {
    throw InputError("options.detection", e.what());
  }
}

// What a trial that ran its plans out travelled, as far as it can be regenerated: its first
// plan (from the version it ran, its options and seed), to the time it reached if it was the
// only plan. Continuations are planned from the robot's own posterior and are left out; leaving
// out evidence of a miss only weakens it. The regenerated plan must be the one the trial ran.
plan::TravelledPath regenerate_first_plan(const v1::TrialRecord& r, const std::string& at,
                                          const std::map<std::string, learn::Skill>& skills) {
  const auto skill = skills.find(r.skill_id());
  if (skill == skills.end()) {
    throw InputError(at + ".skill_id",
                     "'" + r.skill_id() +
                         "' is not among tried_skills: send the version each miss ran with "
                         "(seekctl refine fetches them from the registry), or refine without a "
                         "detection model");
  }
  if (r.plan_ids_size() == 0)
    throw InputError(at + ".plan_ids", "is empty: the miss's plan cannot be checked");
  v1::PlanOptions options = r.options();
  options.set_seed(r.seed());
  options.clear_start();
  options.clear_density();
  const plan::SearchPlan first =
      plan::make_plan(skill->second, from_proto(options, at + ".options"));
  const std::string id = to_proto(first).id();
  if (id != r.plan_ids(0)) {
    throw InputError(at + ".plan_ids[0]",
                     "is " + r.plan_ids(0) + " but its skill, options and seed give " + id +
                         " (a planner of another version?): refine with --since after it, or "
                         "without a detection model");
  }
  plan::TravelledPath path{first.t, first.pose};
  if (r.plans() <= 1 && r.plan_progress() < first.t[first.t.size() - 1]) {
    Eigen::Index rows = 0;
    while (rows < first.t.size() && first.t[rows] <= r.plan_progress()) ++rows;
    path.t = first.t.head(std::max<Eigen::Index>(rows, 1));
    path.pose = first.pose.topRows(path.t.size());
  }
  return path;
}

bool ran_plans_out(const v1::TrialRecord& r) {
  return !r.success() && r.outcome() == "plan exhausted";
}

}  // namespace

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
  std::map<std::string, learn::Skill> skills;
  const bool with_misses = o.has_detection();
  if (with_misses) {
    skills.emplace(skill.id, skill);
    for (int i = 0; i < request.tried_skills_size(); ++i) {
      learn::Skill tried =
          from_proto(request.tried_skills(i), "tried_skills[" + std::to_string(i) + "]");
      if (tried.motion != skill.motion)
        throw InputError("tried_skills[" + std::to_string(i) + "].motion",
                         "must be the refined skill's coordinates");
      skills.emplace(tried.id, std::move(tried));
    }
  }
  const std::optional<plan::DetectionModel> detection =
      with_misses ? std::optional(detection_from_proto(o.detection())) : std::nullopt;

  learn::Evidence evidence;
  evidence.outcomes = static_cast<std::uint32_t>(request.outcomes_size());
  std::vector<int> found;
  std::vector<std::vector<plan::TravelledPath>> missed;
  std::vector<int> found_before;
  std::string hashed;
  for (int i : order) {
    const v1::TrialRecord& r = request.outcomes(i);
    const std::string at = "outcomes[" + std::to_string(i) + "]";
    if (!std::isfinite(r.finished_at())) throw InputError(at + ".finished_at", "must be finite");
    evidence.newest_finished_at = std::max(evidence.newest_finished_at, r.finished_at());
    hashed += r.trial_id();
    hashed += '\n';
    if (with_misses && ran_plans_out(r)) {
      missed.push_back({regenerate_first_plan(r, at, skills)});
      found_before.push_back(static_cast<int>(found.size()));
      hashed += "miss\n";
    }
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
  const learn::MissEvidence misses =
      detection ? plan::miss_evidence(skill, learn::refinement_prior(skill), missed, found_before,
                                      *detection, plan::kMissQuadrature)
                : learn::MissEvidence{};
  return to_proto(learn::refine_skill(skill, positions, evidence, settings, o.family(), misses));
}

v1::DetectionTable to_proto(const plan::DetectionModel& model) {
  v1::DetectionTable out;
  for (double o : model.offsets()) out.add_offsets(o);
  for (double v : model.speeds()) out.add_speeds(v);
  for (Eigen::Index i = 0; i < model.table().rows(); ++i)
    for (Eigen::Index j = 0; j < model.table().cols(); ++j)
      out.add_probability(model.table()(i, j));
  return out;
}

}  // namespace seek::convert
