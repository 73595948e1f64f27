#include "services/planner/learn/fit_skill.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "services/base/content_hash.h"
#include "services/base/error.h"
#include "services/planner/learn/mixture_fit.h"
#include "services/planner/learn/search_frame.h"

namespace seek::learn {
namespace {

void validate_options(const FitOptions& options, size_t demonstration_count) {
  if (demonstration_count == 0) throw InputError("demonstrations", "at least one is needed");
  if (options.motion.empty()) {
    throw InputError("motion", "at least one motion coordinate is needed, e.g. x,y");
  }
  for (Channel c : options.motion) {
    if (!is_pose(c))
      throw InputError("motion", std::string(channel_name(c)) + " is not a pose coordinate");
  }
  for (Channel c : options.wrench) {
    if (!is_wrench(c))
      throw InputError("wrench", std::string(channel_name(c)) + " is not a wrench component");
  }
  if (!(options.rotation_length_scale > 0) || !std::isfinite(options.rotation_length_scale)) {
    throw InputError("rotation_length_scale", "must be a positive number of metres per radian");
  }
  const FitSettings& s = options.settings;
  if (!(s.resample_period >= 0) || !std::isfinite(s.resample_period)) {
    throw InputError("resample_period", "must be 0 (automatic) or a positive period in seconds");
  }
  if (!(s.regularisation >= 0) || !std::isfinite(s.regularisation) || s.regularisation > 1) {
    throw InputError("regularisation",
                     "must be in [0, 1] (relative to each coordinate's variance)");
  }
  if (s.dynamics_components < 1 || s.dynamics_components > 20) {
    throw InputError("dynamics_components", "must be in 1..20");
  }
  if (s.em_restarts < 1 || s.em_restarts > 100)
    throw InputError("em_restarts", "must be in 1..100");
  if (s.components.max_count < 1 || s.components.max_count > 20) {
    throw InputError("max_components", "must be in 1..20");
  }
}

std::string demonstration_hash(const Demonstration& demo) {
  ContentHasher hasher;
  hasher.add(join_channel_names(demo.channels));
  hasher.add(std::span<const double>(demo.t.data(), static_cast<size_t>(demo.t.size())));
  hasher.add(std::span<const double>(demo.values.data(), static_cast<size_t>(demo.values.size())));
  return hasher.finish(16);
}

double quantile(std::vector<double> values, double q) {
  SEEK_CHECK(!values.empty());
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

// Rows of `columns` of a demonstration, as a samples x columns matrix.
Eigen::MatrixXd select_columns(const Demonstration& demo, const std::vector<Channel>& channels) {
  Eigen::MatrixXd out(demo.samples(), static_cast<Eigen::Index>(channels.size()));
  for (size_t j = 0; j < channels.size(); ++j) {
    out.col(static_cast<Eigen::Index>(j)) = demo.values.col(*demo.column(channels[j]));
  }
  return out;
}

Eigen::MatrixXd stack(const std::vector<Eigen::MatrixXd>& blocks) {
  Eigen::Index rows = 0;
  for (const Eigen::MatrixXd& b : blocks) rows += b.rows();
  Eigen::MatrixXd out(rows, blocks.empty() ? 0 : blocks[0].cols());
  Eigen::Index at = 0;
  for (const Eigen::MatrixXd& b : blocks) {
    out.middleRows(at, b.rows()) = b;
    at += b.rows();
  }
  return out;
}

TimingStatistics timing_statistics(const std::vector<Demonstration>& prepared,
                                   const std::vector<Eigen::MatrixXd>& motion,
                                   const Eigen::VectorXd& length_scales) {
  std::vector<double> speeds;
  std::vector<double> periods;
  double duration_sum = 0;
  double path_sum = 0;
  for (size_t d = 0; d < prepared.size(); ++d) {
    const Demonstration& demo = prepared[d];
    double path = 0;
    for (Eigen::Index i = 0; i + 1 < demo.samples(); ++i) {
      const double dt = demo.t[i + 1] - demo.t[i];
      const double step =
          ((motion[d].row(i + 1) - motion[d].row(i)).transpose().cwiseProduct(length_scales))
              .norm();
      path += step;
      speeds.push_back(step / dt);
      periods.push_back(dt);
    }
    duration_sum += demo.t[demo.samples() - 1] - demo.t[0];
    path_sum += path;
  }
  TimingStatistics t;
  const auto n = static_cast<double>(speeds.size());
  const auto demos = static_cast<double>(prepared.size());
  // Recorders sample at whole microseconds; the median of differences of decimal timestamps
  // is that period up to rounding.
  t.sample_period = std::max(1e-6, std::round(quantile(periods, 0.5) * 1e6) * 1e-6);
  double sum = 0;
  for (double s : speeds) sum += s;
  t.speed_mean = sum / n;
  double squares = 0;
  for (double s : speeds) squares += (s - t.speed_mean) * (s - t.speed_mean);
  t.speed_std = std::sqrt(squares / n);
  t.speed_median = quantile(speeds, 0.5);
  t.speed_p10 = quantile(speeds, 0.1);
  t.speed_p90 = quantile(speeds, 0.9);
  std::vector<double> moving;
  for (double s : speeds) {
    if (s > 0.1 * t.speed_p90) moving.push_back(s);
  }
  t.moving_speed_median = moving.empty() ? t.speed_median : quantile(moving, 0.5);
  t.duration_mean = duration_sum / demos;
  t.path_length_mean = path_sum / demos;
  return t;
}

// Integrated autocorrelation time of a series, in samples: 1 + 2 sum of the autocorrelations
// up to the first that is not positive (the initial positive sequence).
double autocorrelation_time(const Eigen::VectorXd& series) {
  const Eigen::Index n = series.size();
  const Eigen::VectorXd centred = series.array() - series.mean();
  const double variance = centred.squaredNorm();
  if (!(variance > 0)) return 1;
  double tau = 1;
  for (Eigen::Index lag = 1; lag < n / 2; ++lag) {
    const double rho = centred.head(n - lag).dot(centred.tail(n - lag)) / variance;
    if (rho <= 0) break;
    tau += 2 * rho;
  }
  return tau;
}

// The number of independent samples the demonstrations are worth: each demonstration's sample
// count over the longest autocorrelation time among its coordinates.
double effective_sample_count(const std::vector<Eigen::MatrixXd>& motion_blocks) {
  double total = 0;
  for (const Eigen::MatrixXd& block : motion_blocks) {
    double tau = 1;
    for (Eigen::Index c = 0; c < block.cols(); ++c)
      tau = std::max(tau, autocorrelation_time(block.col(c)));
    total += static_cast<double>(block.rows()) / tau;
  }
  return std::max(total, 2.0);
}

// The press: fz in contact, on each demonstration's surface (the median height of its contact
// samples) and dipped kDippedDepth or more below it, pooled over the demonstrations.
PressStatistics press_statistics(const std::vector<Demonstration>& demonstrations) {
  std::vector<double> surface_press, dipped_press;
  for (const Demonstration& demo : demonstrations) {
    const std::optional<Eigen::Index> fz = demo.column(Channel::kFz);
    const std::optional<Eigen::Index> z = demo.column(Channel::kZ);
    if (!fz || !z) continue;
    std::vector<double> heights;
    for (Eigen::Index s = 0; s < demo.samples(); ++s) {
      if (demo.values(s, *fz) >= kContactForce) heights.push_back(demo.values(s, *z));
    }
    if (heights.empty()) continue;
    std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
    const double surface = heights[heights.size() / 2];
    for (Eigen::Index s = 0; s < demo.samples(); ++s) {
      const double force = demo.values(s, *fz);
      if (force < kContactForce) continue;
      (surface - demo.values(s, *z) >= kDippedDepth ? dipped_press : surface_press)
          .push_back(force);
    }
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  PressStatistics press;
  press.search = median(surface_press);
  // A few samples dipped are the tool crossing a rim, not a press.
  constexpr std::size_t kEnoughDipped = 10;
  if (dipped_press.size() >= kEnoughDipped) {
    press.seat = median(dipped_press);
    press.seat_samples = static_cast<std::uint32_t>(dipped_press.size());
  }
  return press;
}

}  // namespace

Demonstration prepare_demonstration(const Demonstration& demo, const FitSettings& settings,
                                    bool* resampled) {
  Demonstration out = to_search_frame(unwrap_rotations(demo));
  bool did_resample = false;
  if (settings.resample_period > 0) {
    out = resample_uniform(out, settings.resample_period);
    did_resample = true;
  } else if (has_irregular_period(out)) {
    out = resample_uniform(out, median_period(out));
    did_resample = true;
  }
  if (resampled) *resampled = did_resample;
  return out;
}

Skill fit_skill(const std::vector<Demonstration>& demonstrations, const FitOptions& options) {
  validate_options(options, demonstrations.size());
  Skill skill;
  skill.motion = options.motion;
  skill.wrench = options.wrench;
  skill.rotation_length_scale = options.rotation_length_scale;
  skill.settings = options.settings;

  // Prepare every demonstration; collect motion and dynamics samples.
  std::vector<Demonstration> prepared;
  std::vector<Eigen::MatrixXd> motion_blocks;
  std::vector<Eigen::MatrixXd> dynamics_blocks;
  for (size_t i = 0; i < demonstrations.size(); ++i) {
    const Demonstration& demo = demonstrations[i];
    const std::string where = "demonstrations[" + std::to_string(i) + "]";
    validate_demonstration(demo, demo.name.empty() ? where : demo.name,
                           [&](Eigen::Index sample, int column) {
                             return where + ".samples[" + std::to_string(sample) + "]" +
                                    (column < 0 ? ".t" : ".values[" + std::to_string(column) + "]");
                           });
    require_channels(demo, options.motion, "as a motion coordinate");
    require_channels(demo, options.wrench, "as a wrench component");
    bool resampled = false;
    prepared.push_back(prepare_demonstration(demo, options.settings, &resampled));
    const Demonstration& p = prepared.back();
    skill.demonstrations.push_back({demo.name, static_cast<std::uint32_t>(p.samples()),
                                    p.t[p.samples() - 1] - p.t[0], resampled,
                                    demonstration_hash(demo)});

    const Eigen::MatrixXd motion = select_columns(p, options.motion);
    motion_blocks.push_back(motion);
    if (!options.wrench.empty()) {
      const Eigen::MatrixXd wrench = select_columns(p, options.wrench);
      const Eigen::Index steps = p.samples() - 1;
      Eigen::MatrixXd joint(steps, motion.cols() + wrench.cols());
      for (Eigen::Index s = 0; s < steps; ++s) {
        joint.row(s).head(motion.cols()) =
            (motion.row(s + 1) - motion.row(s)) / (p.t[s + 1] - p.t[s]);
        joint.row(s).tail(wrench.cols()) = -wrench.row(s);  // the action wrench, paper eq. 2
      }
      dynamics_blocks.push_back(std::move(joint));
    }
  }

  // Exploration distribution.
  const auto d = static_cast<Eigen::Index>(options.motion.size());
  MixtureFitOptions mixture_options;
  mixture_options.relative_regularisation = options.settings.regularisation;
  mixture_options.restarts = options.settings.em_restarts;
  mixture_options.seed = options.settings.seed;
  mixture_options.degenerate_std.resize(d);
  for (Eigen::Index j = 0; j < d; ++j) {
    mixture_options.degenerate_std[j] = is_rotation(options.motion[static_cast<size_t>(j)])
                                            ? kDegenerateRotationStd
                                            : kDegenerateTranslationStd;
  }
  mixture_options.effective_samples = effective_sample_count(motion_blocks);
  const Eigen::MatrixXd motion_samples = stack(motion_blocks);
  MixtureFit exploration;
  if (options.settings.components.automatic) {
    MixtureSelection selection = select_gaussian_mixture(
        motion_samples, options.settings.components.max_count, mixture_options);
    exploration = std::move(selection.best);
    skill.exploration.selected_by_bic = true;
    skill.exploration.bic = std::move(selection.bic);
  } else {
    exploration =
        fit_gaussian_mixture(motion_samples, options.settings.components.count, mixture_options);
  }
  skill.exploration.mixture = std::move(exploration.mixture);
  skill.exploration.effective_samples = mixture_options.effective_samples;
  for (Eigen::Index j : exploration.degenerate) {
    skill.exploration.degenerate.push_back(options.motion[static_cast<size_t>(j)]);
    // Never moved: it sits at the search-frame origin, exactly.
    for (GaussianComponent& c : skill.exploration.mixture.components) c.mean[j] = 0;
  }

  // Dynamics: velocities of degenerate coordinates are degenerate too, so that the planned
  // (zero) velocity along them never drives the conditional.
  if (!options.wrench.empty()) {
    const auto m = static_cast<Eigen::Index>(options.wrench.size());
    MixtureFitOptions dynamics_options = mixture_options;
    dynamics_options.effective_samples = 0;
    dynamics_options.degenerate_std = Eigen::VectorXd::Zero(d + m);
    for (Eigen::Index j : exploration.degenerate) {
      dynamics_options.degenerate_std[j] = std::numeric_limits<double>::infinity();
    }
    skill.dynamics.joint =
        fit_gaussian_mixture(stack(dynamics_blocks), options.settings.dynamics_components,
                             dynamics_options)
            .mixture;
  }

  skill.timing = timing_statistics(prepared, motion_blocks, skill.length_scales());
  skill.press = press_statistics(prepared);
  return skill;
}

}  // namespace seek::learn
