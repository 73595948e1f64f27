#include "clients/seekctl/skill_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>

#include "services/planner/learn/gaussian.h"

namespace seek::cli {
namespace {

void append(std::string& out, const char* format, ...) __attribute__((format(printf, 2, 3)));
void append(std::string& out, const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  out += buffer;
}

// A coordinate's value in display units: mm for m, degrees for rad.
double display(Channel c, double value) {
  return is_rotation(c) ? value * 180 / std::numbers::pi : is_pose(c) ? value * 1000 : value;
}
const char* display_unit(Channel c) { return is_rotation(c) ? "deg" : is_pose(c) ? "mm" : "N"; }

std::string coordinate_list(const std::vector<Channel>& channels) {
  std::string out;
  for (size_t i = 0; i < channels.size(); ++i) {
    if (i) out += ", ";
    out += std::string(channel_name(channels[i])) + " [" + std::string(channel_unit(channels[i])) +
           "]";
  }
  return out.empty() ? "(none)" : out;
}

void append_component(std::string& out, const learn::GaussianComponent& c,
                      const std::vector<Channel>& motion) {
  const auto d = static_cast<Eigen::Index>(motion.size());
  append(out, "    %-12s", "mean");
  for (Eigen::Index i = 0; i < d; ++i) {
    append(out, "  %s %9.3f %-3s",
           std::string(channel_name(motion[static_cast<size_t>(i)])).c_str(),
           display(motion[static_cast<size_t>(i)], c.mean[i]),
           display_unit(motion[static_cast<size_t>(i)]));
  }
  append(out, "\n    %-12s", "std");
  for (Eigen::Index i = 0; i < d; ++i) {
    const Channel ch = motion[static_cast<size_t>(i)];
    append(out, "  %s %9.3f %-3s", std::string(channel_name(ch)).c_str(),
           display(ch, std::sqrt(c.covariance(i, i))), display_unit(ch));
  }
  out += "\n";
  if (d > 1) {
    append(out, "    %-12s", "correlation");
    for (Eigen::Index i = 0; i < d; ++i) {
      for (Eigen::Index j = i + 1; j < d; ++j) {
        const double denominator = std::sqrt(c.covariance(i, i) * c.covariance(j, j));
        const std::string pair = std::string(channel_name(motion[static_cast<size_t>(i)])) + "-" +
                                 std::string(channel_name(motion[static_cast<size_t>(j)]));
        if (denominator > 0) {
          append(out, "  %s %+.3f", pair.c_str(), c.covariance(i, j) / denominator);
        } else {
          append(out, "  %s   n/a ", pair.c_str());
        }
      }
    }
    out += "\n";
  }
}

}  // namespace

std::string format_skill_summary(const learn::Skill& skill) {
  std::string out;
  size_t samples = 0;
  for (const learn::DemonstrationSummary& d : skill.demonstrations) samples += d.samples;
  append(out, "skill %s: %zu demonstration(s), %zu samples\n", skill.id.c_str(),
         skill.demonstrations.size(), samples);
  append(out, "  motion   %s\n", coordinate_list(skill.motion).c_str());
  append(out, "  wrench   %s\n", coordinate_list(skill.wrench).c_str());

  // Exploration distribution.
  const auto& mixture = skill.exploration.mixture;
  append(out, "\nexploration distribution (search frame): %zu Gaussian component(s)",
         mixture.components.size());
  if (skill.exploration.selected_by_bic) {
    append(out,
           ", K chosen by BIC over %.0f effective samples:", skill.exploration.effective_samples);
    for (size_t k = 0; k < skill.exploration.bic.size(); ++k) {
      append(out, " K=%zu %.1f", k + 1, skill.exploration.bic[k]);
    }
  }
  out += "\n";
  for (size_t k = 0; k < mixture.components.size(); ++k) {
    append(out, "  component %zu, weight %.3f\n", k + 1, mixture.components[k].weight);
    append_component(out, mixture.components[k], skill.motion);
  }
  if (!skill.exploration.degenerate.empty()) {
    append(out, "  never moved (plans hold them at 0): %s\n",
           join_channel_names(skill.exploration.degenerate, ", ").c_str());
  }

  // Dynamics: what the model predicts at the demonstrators' typical speed along each axis.
  out += "\ndynamics (velocity -> action wrench): ";
  if (skill.dynamics.empty()) {
    out += "none (no wrench components)\n";
  } else {
    append(out, "%zu joint Gaussian component(s)\n", skill.dynamics.joint.components.size());
    const auto d = static_cast<Eigen::Index>(skill.motion.size());
    const learn::GaussianMixtureRegression regression(skill.dynamics.joint, d);
    const Eigen::VectorXd scales = skill.length_scales();
    const double speed = skill.timing.moving_speed_median;
    for (Eigen::Index i = 0; i < d; ++i) {
      const Channel c = skill.motion[static_cast<size_t>(i)];
      if (std::find(skill.exploration.degenerate.begin(), skill.exploration.degenerate.end(), c) !=
          skill.exploration.degenerate.end()) {
        continue;
      }
      Eigen::VectorXd velocity = Eigen::VectorXd::Zero(d);
      velocity[i] = speed / scales[i];
      const Eigen::VectorXd wrench = regression.mean(velocity);
      append(out, "  moving +%s at %.1f %s/s:", std::string(channel_name(c)).c_str(),
             display(c, velocity[i]), display_unit(c));
      for (size_t w = 0; w < skill.wrench.size(); ++w) {
        append(out, "  %s %+7.2f %s", std::string(channel_name(skill.wrench[w])).c_str(),
               wrench[static_cast<Eigen::Index>(w)],
               std::string(channel_unit(skill.wrench[w])).c_str());
      }
      out += "\n";
    }
  }

  // Timing.
  const learn::TimingStatistics& t = skill.timing;
  append(out,
         "\ntiming: sample period %.2f ms; speed median %.2f mm/s (p10 %.2f, p90 %.2f, moving "
         "median %.2f); mean demonstration %.2f s over %.1f mm\n",
         t.sample_period * 1000, t.speed_median * 1000, t.speed_p10 * 1000, t.speed_p90 * 1000,
         t.moving_speed_median * 1000, t.duration_mean, t.path_length_mean * 1000);

  // Press: what seek-agent presses with by default, and its reflex.
  const learn::PressStatistics& press = skill.press;
  if (press.search > 0) {
    append(out, "\npress: %.1f N on the surface (seek-agent's default press)", press.search);
    if (press.seat > 0) {
      append(out, "; %.1f N once dipped into the hole's edge (%u samples)%s", press.seat,
             press.seat_samples,
             press.seat > 1.2 * press.search ? ": the reflex presses this hard" : "");
    }
    out += "\n";
  } else {
    out +=
        "\npress: not measured (no fz in the demonstrations); seek-agent presses its "
        "configured controller.pressing_force (default 10 N)\n";
  }
  out += "\ndemonstrations:\n";
  for (const learn::DemonstrationSummary& d : skill.demonstrations) {
    append(out, "  %-56s %7u samples %8.2f s%s\n", d.name.c_str(), d.samples, d.duration,
           d.resampled ? "  (irregular period: resampled)" : "");
  }
  return out;
}

}  // namespace seek::cli
