#include "services/planner/convert/skill_convert.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "services/base/content_hash.h"
#include "services/base/error.h"
#include "services/planner/convert/message_hash.h"

namespace seek::convert {
namespace {

using google::protobuf::RepeatedField;
using google::protobuf::RepeatedPtrField;

std::string indexed(const std::string& path, const char* field, int index) {
  return path + "." + field + "[" + std::to_string(index) + "]";
}

std::vector<std::string> strings(const RepeatedPtrField<std::string>& field) {
  return {field.begin(), field.end()};
}

double require_finite(double value, const std::string& where) {
  if (!std::isfinite(value)) throw InputError(where, "must be a finite number");
  return value;
}

std::vector<Channel> channels_with_units(const RepeatedPtrField<std::string>& names,
                                         const RepeatedPtrField<std::string>& units, bool pose,
                                         const std::string& names_path,
                                         const std::string& units_path) {
  std::vector<Channel> channels = parse_channel_names(strings(names), pose, names_path);
  if (units.size() != names.size()) {
    throw InputError(units_path, "has " + std::to_string(units.size()) + " units; expected " +
                                     std::to_string(names.size()) + ", one per coordinate");
  }
  for (int i = 0; i < units.size(); ++i) {
    const std::string_view expected = channel_unit(channels[static_cast<size_t>(i)]);
    if (units[i] != expected) {
      throw InputError(units_path + "[" + std::to_string(i) + "]",
                       "'" + units[i] + "' is not the unit of " + names[i] + "; expected " +
                           std::string(expected));
    }
  }
  return channels;
}

}  // namespace

// ---- Gaussian mixtures ----

void mixture_to_proto(const learn::GaussianMixture& mixture, v1::GaussianMixture* out) {
  for (const learn::GaussianComponent& c : mixture.components) {
    v1::GaussianComponent* component = out->add_components();
    component->set_weight(c.weight);
    for (Eigen::Index i = 0; i < c.mean.size(); ++i) component->add_mean(c.mean[i]);
    for (Eigen::Index r = 0; r < c.covariance.rows(); ++r) {
      for (Eigen::Index col = 0; col < c.covariance.cols(); ++col) {
        component->add_covariance(c.covariance(r, col));
      }
    }
  }
}

learn::GaussianMixture mixture_from_proto(const v1::GaussianMixture& message, int dimension,
                                          const std::string& path) {
  if (message.components_size() == 0) {
    throw InputError(path + ".components", "a mixture needs at least one component");
  }
  learn::GaussianMixture mixture;
  double weight_sum = 0;
  for (int k = 0; k < message.components_size(); ++k) {
    const v1::GaussianComponent& c = message.components(k);
    const std::string at = indexed(path, "components", k);
    learn::GaussianComponent component;
    component.weight = require_finite(c.weight(), at + ".weight");
    if (component.weight < 0 || component.weight > 1) {
      throw InputError(at + ".weight", "must be in [0, 1]");
    }
    weight_sum += component.weight;
    if (c.mean_size() != dimension) {
      throw InputError(at + ".mean", "has " + std::to_string(c.mean_size()) + " values; expected " +
                                         std::to_string(dimension));
    }
    if (c.covariance_size() != dimension * dimension) {
      throw InputError(at + ".covariance", "has " + std::to_string(c.covariance_size()) +
                                               " values; expected " + std::to_string(dimension) +
                                               " x " + std::to_string(dimension) + ", row-major");
    }
    component.mean.resize(dimension);
    component.covariance.resize(dimension, dimension);
    for (int i = 0; i < dimension; ++i) {
      component.mean[i] = require_finite(c.mean(i), at + ".mean[" + std::to_string(i) + "]");
      for (int j = 0; j < dimension; ++j) {
        const int index = i * dimension + j;
        component.covariance(i, j) =
            require_finite(c.covariance(index), at + ".covariance[" + std::to_string(index) + "]");
      }
    }
    const Eigen::MatrixXd& s = component.covariance;
    const double scale = std::max(s.cwiseAbs().maxCoeff(), 1e-300);
    if ((s - s.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
      throw InputError(at + ".covariance", "is not symmetric");
    }
    if (dimension > 0) {
      const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s).eigenvalues()[0];
      if (smallest < -1e-9 * scale) {
        throw InputError(at + ".covariance", "is not positive semi-definite (eigenvalue " +
                                                 std::to_string(smallest) + ")");
      }
    }
    mixture.components.push_back(std::move(component));
  }
  if (std::fabs(weight_sum - 1) > 1e-6) {
    throw InputError(path + ".components",
                     "weights sum to " + std::to_string(weight_sum) + "; expected 1");
  }
  return mixture;
}

// ---- demonstrations ----

v1::Demonstration to_proto(const Demonstration& demo) {
  v1::Demonstration out;
  out.set_name(demo.name);
  for (Channel c : demo.channels) out.add_channels(std::string(channel_name(c)));
  for (Eigen::Index i = 0; i < demo.samples(); ++i) {
    v1::DemonstrationSample* sample = out.add_samples();
    sample->set_t(demo.t[i]);
    for (Eigen::Index c = 0; c < demo.values.cols(); ++c) sample->add_values(demo.values(i, c));
  }
  return out;
}

Demonstration from_proto(const v1::Demonstration& message, const std::string& path) {
  Demonstration demo;
  demo.name = message.name().empty() ? path : message.name();
  demo.channels_origin = path + ".channels";
  // Duplicates and kinds are checked here; a demonstration holds pose and wrench channels.
  for (int i = 0; i < message.channels_size(); ++i) {
    const std::optional<Channel> c = parse_channel(message.channels(i));
    if (!c) {
      throw InputError(indexed(path, "channels", i),
                       "'" + message.channels(i) +
                           "' is not a channel; expected x y z rx ry rz fx fy fz tx ty tz");
    }
    demo.channels.push_back(*c);
  }
  const auto channels = static_cast<int>(demo.channels.size());
  demo.t.resize(message.samples_size());
  demo.values.resize(message.samples_size(), channels);
  for (int i = 0; i < message.samples_size(); ++i) {
    const v1::DemonstrationSample& sample = message.samples(i);
    if (sample.values_size() != channels) {
      throw InputError(indexed(path, "samples", i) + ".values",
                       "has " + std::to_string(sample.values_size()) + " values; expected " +
                           std::to_string(channels) + ", one per channel");
    }
    demo.t[i] = sample.t();
    for (int c = 0; c < channels; ++c) demo.values(i, c) = sample.values(c);
  }
  validate_demonstration(demo, path, [&](Eigen::Index sample, int column) {
    const std::string at = indexed(path, "samples", static_cast<int>(sample));
    return column < 0 ? at + ".t" : at + ".values[" + std::to_string(column) + "]";
  });
  return demo;
}

// ---- skills ----

std::string skill_content_id(const v1::Skill& message) {
  v1::Skill copy = message;
  copy.clear_id();
  copy.clear_signature();  // who vouches for the content is not the content
  return message_content_hash(copy);
}

v1::Skill to_proto(const learn::Skill& skill) {
  v1::Skill out;
  for (Channel c : skill.motion) {
    out.add_motion(std::string(channel_name(c)));
    out.add_motion_units(std::string(channel_unit(c)));
  }
  for (Channel c : skill.wrench) {
    out.add_wrench(std::string(channel_name(c)));
    out.add_wrench_units(std::string(channel_unit(c)));
  }
  out.set_rotation_length_scale(skill.rotation_length_scale);

  v1::ExplorationDistribution* exploration = out.mutable_exploration();
  mixture_to_proto(skill.exploration.mixture, exploration->mutable_mixture());
  for (Channel c : skill.exploration.degenerate)
    exploration->add_degenerate(std::string(channel_name(c)));
  exploration->set_components_selected_by_bic(skill.exploration.selected_by_bic);
  for (double b : skill.exploration.bic) exploration->add_bic(b);
  exploration->set_effective_samples(skill.exploration.effective_samples);
  if (!skill.dynamics.empty())
    mixture_to_proto(skill.dynamics.joint, out.mutable_dynamics()->mutable_joint());

  const learn::TimingStatistics& t = skill.timing;
  v1::TimingStatistics* timing = out.mutable_timing();
  timing->set_sample_period(t.sample_period);
  timing->set_speed_mean(t.speed_mean);
  timing->set_speed_std(t.speed_std);
  timing->set_speed_median(t.speed_median);
  timing->set_speed_p10(t.speed_p10);
  timing->set_speed_p90(t.speed_p90);
  timing->set_moving_speed_median(t.moving_speed_median);
  timing->set_duration_mean(t.duration_mean);
  timing->set_path_length_mean(t.path_length_mean);
  if (skill.press.search > 0 || skill.press.seat > 0) {
    v1::PressStatistics* press = out.mutable_press();
    press->set_search(skill.press.search);
    press->set_seat(skill.press.seat);
    press->set_seat_samples(skill.press.seat_samples);
  }

  v1::Provenance* provenance = out.mutable_provenance();
  for (const learn::DemonstrationSummary& d : skill.demonstrations) {
    v1::DemonstrationSummary* summary = provenance->add_demonstrations();
    summary->set_name(d.name);
    summary->set_samples(d.samples);
    summary->set_duration(d.duration);
    summary->set_resampled(d.resampled);
    summary->set_content_hash(d.content_hash);
  }
  const learn::FitSettings& s = skill.settings;
  v1::FitSettings* settings = provenance->mutable_settings();
  settings->set_components(s.components.to_string());
  settings->set_max_components(static_cast<std::uint32_t>(s.components.max_count));
  settings->set_dynamics_components(static_cast<std::uint32_t>(s.dynamics_components));
  settings->set_regularisation(s.regularisation);
  settings->set_em_restarts(static_cast<std::uint32_t>(s.em_restarts));
  settings->set_seed(s.seed);
  settings->set_resample_period(s.resample_period);
  provenance->set_fit_algorithm_version(skill.fit_algorithm_version);
  if (skill.lineage.generation > 0 || !skill.lineage.family.empty()) {
    const learn::Lineage& l = skill.lineage;
    v1::Lineage* lineage = out.mutable_lineage();
    lineage->set_family(l.family);
    if (l.generation > 0) {
      lineage->set_generation(l.generation);
      lineage->set_parent_id(l.parent_id);
      lineage->set_prior_id(l.prior_id);
      mixture_to_proto(l.prior, lineage->mutable_prior());
      v1::Evidence* e = lineage->mutable_evidence();
      e->set_outcomes(l.evidence.outcomes);
      e->set_found_positions(l.evidence.found_positions);
      e->set_misses(l.evidence.misses);
      e->set_weight(l.evidence.weight);
      e->set_prior_strength(l.evidence.prior_strength);
      e->set_half_life(l.evidence.half_life);
      e->set_outcomes_hash(l.evidence.outcomes_hash);
      e->set_newest_finished_at(l.evidence.newest_finished_at);
    }
  }

  out.set_id(skill_content_id(out));
  return out;
}

learn::Skill from_proto(const v1::Skill& message, const std::string& path) {
  learn::Skill skill;
  skill.motion = channels_with_units(message.motion(), message.motion_units(), true,
                                     path + ".motion", path + ".motion_units");
  if (skill.motion.empty())
    throw InputError(path + ".motion", "a skill needs at least one motion coordinate");
  skill.wrench = channels_with_units(message.wrench(), message.wrench_units(), false,
                                     path + ".wrench", path + ".wrench_units");
  skill.rotation_length_scale =
      require_finite(message.rotation_length_scale(), path + ".rotation_length_scale");
  if (!(skill.rotation_length_scale > 0)) {
    throw InputError(path + ".rotation_length_scale", "must be positive (metres per radian)");
  }
  const auto d = static_cast<int>(skill.motion.size());
  const auto m = static_cast<int>(skill.wrench.size());

  // Exploration: a mixture over the motion coordinates; degenerate ones have zero variance.
  const std::string exploration_path = path + ".exploration";
  if (!message.has_exploration()) throw InputError(exploration_path, "is missing");
  const v1::ExplorationDistribution& exploration = message.exploration();
  skill.exploration.mixture =
      mixture_from_proto(exploration.mixture(), d, exploration_path + ".mixture");
  skill.exploration.degenerate = parse_channel_names(strings(exploration.degenerate()), true,
                                                     exploration_path + ".degenerate");
  for (size_t i = 0; i < skill.exploration.degenerate.size(); ++i) {
    const Channel c = skill.exploration.degenerate[i];
    const auto at = std::find(skill.motion.begin(), skill.motion.end(), c);
    const std::string where = exploration_path + ".degenerate[" + std::to_string(i) + "]";
    if (at == skill.motion.end())
      throw InputError(where, "is not a motion coordinate of the skill");
    const auto j = static_cast<Eigen::Index>(at - skill.motion.begin());
    for (const learn::GaussianComponent& component : skill.exploration.mixture.components) {
      if (component.covariance.row(j).cwiseAbs().maxCoeff() != 0 || component.mean[j] != 0) {
        throw InputError(where, "a degenerate coordinate must have mean 0 and zero covariance");
      }
    }
  }
  skill.exploration.selected_by_bic = exploration.components_selected_by_bic();
  skill.exploration.bic.assign(exploration.bic().begin(), exploration.bic().end());
  skill.exploration.effective_samples =
      require_finite(exploration.effective_samples(), exploration_path + ".effective_samples");

  // Dynamics: over [velocities, action wrench]; absent when the skill has no wrench.
  const std::string dynamics_path = path + ".dynamics.joint";
  if (m > 0) {
    if (!message.has_dynamics())
      throw InputError(path + ".dynamics", "is missing (the skill has wrench components)");
    skill.dynamics.joint = mixture_from_proto(message.dynamics().joint(), d + m, dynamics_path);
  } else if (message.has_dynamics() && message.dynamics().joint().components_size() > 0) {
    throw InputError(dynamics_path, "must be empty: the skill has no wrench components");
  }

  const v1::TimingStatistics& t = message.timing();
  const std::string timing_path = path + ".timing";
  auto non_negative = [&](double value, const char* field) {
    require_finite(value, timing_path + "." + field);
    if (value < 0) throw InputError(timing_path + "." + field, "must not be negative");
    return value;
  };
  skill.timing.sample_period = non_negative(t.sample_period(), "sample_period");
  if (!(skill.timing.sample_period > 0))
    throw InputError(timing_path + ".sample_period", "must be positive (s)");
  skill.timing.speed_mean = non_negative(t.speed_mean(), "speed_mean");
  skill.timing.speed_std = non_negative(t.speed_std(), "speed_std");
  skill.timing.speed_median = non_negative(t.speed_median(), "speed_median");
  skill.timing.speed_p10 = non_negative(t.speed_p10(), "speed_p10");
  skill.timing.speed_p90 = non_negative(t.speed_p90(), "speed_p90");
  skill.timing.moving_speed_median = non_negative(t.moving_speed_median(), "moving_speed_median");
  skill.timing.duration_mean = non_negative(t.duration_mean(), "duration_mean");
  skill.timing.path_length_mean = non_negative(t.path_length_mean(), "path_length_mean");
  // A press beyond what an LWR4+ and its 80 N default force limit take is a corrupt file.
  auto press = [&](double value, const char* field) {
    const std::string at = path + ".press." + field;
    require_finite(value, at);
    if (value < 0 || value > 200) throw InputError(at, "must be 0 to 200 N");
    return value;
  };
  skill.press.search = press(message.press().search(), "search");
  skill.press.seat = press(message.press().seat(), "seat");
  skill.press.seat_samples = message.press().seat_samples();

  const v1::Provenance& provenance = message.provenance();
  for (const v1::DemonstrationSummary& summary : provenance.demonstrations()) {
    skill.demonstrations.push_back({summary.name(), summary.samples(), summary.duration(),
                                    summary.resampled(), summary.content_hash()});
  }
  const v1::FitSettings& s = provenance.settings();
  if (!s.components().empty()) {
    skill.settings.components =
        learn::ComponentCount::parse(s.components(), path + ".provenance.settings.components");
  }
  skill.settings.components.max_count = static_cast<int>(s.max_components());
  skill.settings.dynamics_components = static_cast<int>(s.dynamics_components());
  skill.settings.regularisation = s.regularisation();
  skill.settings.em_restarts = static_cast<int>(s.em_restarts());
  skill.settings.seed = s.seed();
  skill.settings.resample_period = s.resample_period();
  skill.fit_algorithm_version = provenance.fit_algorithm_version();

  if (message.has_lineage() && message.lineage().generation() > 0) {
    const v1::Lineage& l = message.lineage();
    const std::string at = path + ".lineage";
    learn::Lineage& lineage = skill.lineage;
    lineage.family = l.family();
    lineage.generation = l.generation();
    lineage.parent_id = l.parent_id();
    lineage.prior_id = l.prior_id();
    if (lineage.family.empty())
      throw InputError(at + ".family", "a refined skill names its family");
    lineage.prior = mixture_from_proto(l.prior(), d, at + ".prior");
    if (lineage.prior.components.size() != skill.exploration.mixture.components.size()) {
      throw InputError(at + ".prior.components", "must have as many components as the exploration");
    }
    const v1::Evidence& e = l.evidence();
    lineage.evidence = {
        e.outcomes(),
        e.found_positions(),
        e.misses(),
        require_finite(e.weight(), at + ".evidence.weight"),
        require_finite(e.prior_strength(), at + ".evidence.prior_strength"),
        require_finite(e.half_life(), at + ".evidence.half_life"),
        e.outcomes_hash(),
        require_finite(e.newest_finished_at(), at + ".evidence.newest_finished_at")};
  } else if (message.has_lineage() && !message.lineage().family().empty()) {
    skill.lineage.family =
        message.lineage().family();  // a demonstrations' skill named for a family
  }

  const std::string content_id = skill_content_id(message);
  if (!message.id().empty() && message.id() != content_id) {
    throw InputError(path + ".id", "'" + message.id() + "' does not match the content hash '" +
                                       content_id +
                                       "': the skill was edited. Clear the id to accept the edit");
  }
  skill.id = content_id;
  return skill;
}

}  // namespace seek::convert
