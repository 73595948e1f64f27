#include "services/plot/figures.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>

#include "services/base/error.h"
#include "services/plot/svg.h"

namespace seek::plot {
namespace {

constexpr double kPanelWidth = 380, kPanelHeight = 340, kPanelGap = 95, kLeft = 75, kTop = 60;
constexpr double kFigureHeight = kTop + kPanelHeight + 60;

double panel_left(int index) { return kLeft + index * (kPanelWidth + kPanelGap); }
double figure_width(int panels) { return panel_left(panels) - kPanelGap + 30; }

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

// A motion coordinate as drawn: millimetres or degrees.
struct Axis {
  Eigen::Index column = 0;
  double factor = 1;
  std::string label;
};

Axis axis_of(const std::vector<Channel>& motion, Eigen::Index column) {
  const Channel c = motion[static_cast<std::size_t>(column)];
  const bool rotation = is_rotation(c);
  return {column, rotation ? 180 / std::numbers::pi : 1000,
          std::string(channel_name(c)) + (rotation ? " (deg)" : " (mm)")};
}

// The panels of motion coordinates to draw: the first two, and the first with the third.
std::vector<std::pair<Axis, Axis>> motion_views(const std::vector<Channel>& motion) {
  std::vector<std::pair<Axis, Axis>> views = {{axis_of(motion, 0), axis_of(motion, 1)}};
  if (motion.size() >= 3) views.push_back({axis_of(motion, 0), axis_of(motion, 2)});
  return views;
}

struct Gaussian2 {
  double weight;
  Eigen::Vector2d mean;
  Eigen::Matrix2d covariance;
};

// The mixture's marginal over two coordinates, in drawing units. Degenerate (never moved)
// coordinates get a sliver of variance so that the picture stays finite.
std::vector<Gaussian2> marginal(const learn::GaussianMixture& mixture, const Axis& a,
                                const Axis& b) {
  std::vector<Gaussian2> out;
  for (const learn::GaussianComponent& c : mixture.components) {
    Gaussian2 g{c.weight,
                {c.mean[a.column] * a.factor, c.mean[b.column] * b.factor},
                Eigen::Matrix2d::Zero()};
    g.covariance << c.covariance(a.column, a.column) * a.factor * a.factor,
        c.covariance(a.column, b.column) * a.factor * b.factor,
        c.covariance(b.column, a.column) * a.factor * b.factor,
        c.covariance(b.column, b.column) * b.factor * b.factor;
    const double floor = 1e-4 * std::max(g.covariance.trace(), 1e-6);
    g.covariance.diagonal().array() += floor;
    out.push_back(g);
  }
  return out;
}

Range gaussian_extent(const std::vector<Gaussian2>& gs, int axis) {
  Range r{1e300, -1e300};
  for (const Gaussian2& g : gs) {
    const double s = 3 * std::sqrt(g.covariance(axis, axis));
    r = r.include({g.mean[axis] - s, g.mean[axis] + s});
  }
  return r;
}

double density_at(const std::vector<Gaussian2>& gs, double x, double y) {
  double sum = 0;
  for (const Gaussian2& g : gs) {
    const Eigen::Vector2d d(x - g.mean[0], y - g.mean[1]);
    sum += g.weight / (2 * std::numbers::pi * std::sqrt(g.covariance.determinant())) *
           std::exp(-0.5 * d.dot(g.covariance.inverse() * d));
  }
  return sum;
}

// The exploration distribution: its density shaded, each component's 1- and 2-sigma ellipse.
void draw_exploration(Panel& panel, const std::vector<Gaussian2>& gs) {
  panel.heat_map([&](double x, double y) { return density_at(gs, x, y); });
  for (std::size_t k = 0; k < gs.size(); ++k) {
    panel.ellipse(gs[k].mean, gs[k].covariance, 1, {"#08306b", 1.0, 0.9, false},
                  k == 0 ? "1 and 2 sigma" : "");
    panel.ellipse(gs[k].mean, gs[k].covariance, 2, {"#08306b", 1.0, 0.9, true});
  }
}

Eigen::VectorXd column(const Eigen::MatrixXd& m, const Axis& axis) {
  return m.col(axis.column) * axis.factor;
}

Eigen::VectorXd point(double value) { return Eigen::VectorXd::Constant(1, value); }

std::string short_id(const std::string& id) { return id.empty() ? "(no id)" : id.substr(0, 16); }

void require_two_motion_coordinates(const std::vector<Channel>& motion, const std::string& what) {
  if (motion.size() < 2) {
    throw InputError(what + ".motion", "has " + std::to_string(motion.size()) +
                                           " coordinate(s); a figure needs at least two (x, y)");
  }
}

std::string wrench_label(Channel c) {
  return std::string(channel_name(c)) + " (" + std::string(channel_unit(c)) + ")";
}

// What the dynamics model predicts for moving in each direction of the first two motion
// coordinates at `speed` (scaled m/s).
void draw_dynamics(Figure& figure, int index, const learn::Skill& skill) {
  const double speed = skill.timing.moving_speed_median;
  if (skill.dynamics.empty() || skill.wrench.empty()) {
    Panel& panel = figure.add_panel(panel_left(index), kTop, kPanelWidth, kPanelHeight, {0, 360},
                                    {-1, 1}, "how hard they pushed while moving",
                                    "direction of motion (deg)", "feed-forward");
    panel.note("no dynamics model: the skill was fitted without wrench channels");
    return;
  }
  const learn::GaussianMixtureRegression regression(skill.dynamics.joint,
                                                    static_cast<Eigen::Index>(skill.motion.size()));
  constexpr int kDirections = 73;
  Eigen::VectorXd angle(kDirections);
  Eigen::MatrixXd wrench(kDirections, static_cast<Eigen::Index>(skill.wrench.size()));
  for (int i = 0; i < kDirections; ++i) {
    angle[i] = 360.0 * i / (kDirections - 1);
    Eigen::VectorXd velocity =
        Eigen::VectorXd::Zero(static_cast<Eigen::Index>(skill.motion.size()));
    velocity[0] = speed * std::cos(angle[i] * std::numbers::pi / 180);
    velocity[1] = speed * std::sin(angle[i] * std::numbers::pi / 180);
    // A scaled speed is m/s; a rotation coordinate's rate is that over the length scale.
    velocity = velocity.cwiseQuotient(skill.length_scales());
    wrench.row(i) = regression.mean(velocity).transpose();
  }
  Range y = Range::of(wrench.reshaped()).include({0, 0}).padded(0.08);
  Panel& panel =
      figure.add_panel(panel_left(index), kTop, kPanelWidth, kPanelHeight, {0, 360}, y,
                       "how hard they pushed while moving",
                       "direction of motion in " + std::string(channel_name(skill.motion[0])) +
                           "-" + std::string(channel_name(skill.motion[1])) + " (deg)",
                       "predicted feed-forward wrench");
  for (Eigen::Index c = 0; c < wrench.cols(); ++c) {
    panel.line(angle, wrench.col(c), {palette(static_cast<int>(c))},
               wrench_label(skill.wrench[static_cast<std::size_t>(c)]));
  }
  panel.note(format("at the demonstrators' median speed, %.1f mm/s", 1000 * speed));
}

}  // namespace

std::string skill_figure(const learn::Skill& skill,
                         const std::vector<plan::TimedTrajectory>& demonstrations,
                         const std::vector<std::string>& demonstration_names) {
  require_two_motion_coordinates(skill.motion, "skill");
  const auto views = motion_views(skill.motion);
  const int components = static_cast<int>(skill.exploration.mixture.components.size());
  Figure figure(figure_width(static_cast<int>(views.size()) + 1), kFigureHeight,
                "skill " + short_id(skill.id) + ": " + std::to_string(components) +
                    " exploration component" + (components == 1 ? "" : "s") + " from " +
                    std::to_string(skill.demonstrations.size()) + " demonstration" +
                    (skill.demonstrations.size() == 1 ? "" : "s"));
  for (std::size_t v = 0; v < views.size(); ++v) {
    const auto& [a, b] = views[v];
    const std::vector<Gaussian2> gs = marginal(skill.exploration.mixture, a, b);
    Range x = gaussian_extent(gs, 0), y = gaussian_extent(gs, 1);
    for (const plan::TimedTrajectory& d : demonstrations) {
      x = x.include(Range::of(column(d.pose, a)));
      y = y.include(Range::of(column(d.pose, b)));
    }
    Panel& panel = figure.add_panel(panel_left(static_cast<int>(v)), kTop, kPanelWidth,
                                    kPanelHeight, x.padded(0.04), y.padded(0.04),
                                    "where the demonstrators searched", a.label, b.label, true);
    draw_exploration(panel, gs);
    for (std::size_t d = 0; d < demonstrations.size(); ++d) {
      const std::string label =
          d == 0 ? (demonstrations.size() == 1 ? demonstration_names[0] : "demonstrations") : "";
      panel.line(column(demonstrations[d].pose, a), column(demonstrations[d].pose, b),
                 {palette(1), 0.8, 0.7}, label);
    }
    panel.markers(point(0), point(0), {"#000000"}, 3.5, "search-frame origin (start)");
    if (v == 0) panel.note("density of the exploration distribution, marginal");
  }
  draw_dynamics(figure, static_cast<int>(views.size()), skill);
  return figure.svg();
}

std::string plan_figure(const plan::SearchPlan& plan, const learn::Skill* skill) {
  require_two_motion_coordinates(plan.motion, "plan");
  if (skill && skill->motion != plan.motion)
    skill = nullptr;  // not the plan's: nothing to draw under it
  const auto views = motion_views(plan.motion);
  const std::string planner(plan::planner_name(plan.request.planner));
  Figure figure(figure_width(static_cast<int>(views.size()) + 1), kFigureHeight,
                "plan " + short_id(plan.id) + " (" + planner + ", seed " +
                    std::to_string(plan.request.seed) +
                    "): " + format("%.0f mm", 1000 * plan.statistics.path_length) +
                    format(" in %.1f s", plan.statistics.duration) +
                    format(", ergodic metric %.2e", plan.statistics.ergodic_metric));
  const Eigen::Index n = plan.pose.rows();
  for (std::size_t v = 0; v < views.size(); ++v) {
    const auto& [a, b] = views[v];
    Range x = Range::of(column(plan.pose, a)), y = Range::of(column(plan.pose, b));
    std::vector<Gaussian2> gs;
    if (skill) {
      gs = marginal(skill->exploration.mixture, a, b);
      x = x.include(gaussian_extent(gs, 0));
      y = y.include(gaussian_extent(gs, 1));
    }
    Panel& panel =
        figure.add_panel(panel_left(static_cast<int>(v)), kTop, kPanelWidth, kPanelHeight,
                         x.padded(0.04), y.padded(0.04), "the search path", a.label, b.label, true);
    if (skill) draw_exploration(panel, gs);
    if (plan.itinerary_points.rows() > 0) {
      panel.markers(column(plan.itinerary_points, a), column(plan.itinerary_points, b),
                    {kGrey, 1, 0.9}, 1.6, "sampled points");
    }
    panel.line(column(plan.pose, a), column(plan.pose, b), {palette(1), 1.2}, "path");
    // Feed-forward force arrows on a few waypoints, as long as 8 % of the panel for the largest.
    const std::size_t fa = 0, fb = 1;
    if (plan.feed_forward.cols() >= 2 && is_wrench(plan.wrench[fa])) {
      const Eigen::Index stride = std::max<Eigen::Index>(1, n / 50);
      const Eigen::Index arrows = (n + stride - 1) / stride;
      Eigen::VectorXd px(arrows), py(arrows), fx(arrows), fy(arrows);
      for (Eigen::Index i = 0; i < arrows; ++i) {
        px[i] = plan.pose(i * stride, a.column) * a.factor;
        py[i] = plan.pose(i * stride, b.column) * b.factor;
        fx[i] = plan.feed_forward(i * stride, static_cast<Eigen::Index>(fa));
        fy[i] = plan.feed_forward(i * stride, static_cast<Eigen::Index>(fb));
      }
      const double largest = std::sqrt((fx.array().square() + fy.array().square()).maxCoeff());
      if (largest > 0 && v == 0) {
        const double scale = 0.08 * std::max(x.span(), y.span()) / largest;
        panel.arrows(px, py, fx * scale, fy * scale, {palette(2), 1.1},
                     "feed-forward " + std::string(channel_name(plan.wrench[fa])) + "," +
                         std::string(channel_name(plan.wrench[fb])));
        panel.note(format("arrows: largest %.1f N", largest));
      }
    }
    panel.markers(point(plan.pose(0, a.column) * a.factor),
                  point(plan.pose(0, b.column) * b.factor), {"#000000"}, 4, "start");
    panel.markers(point(plan.pose(n - 1, a.column) * a.factor),
                  point(plan.pose(n - 1, b.column) * b.factor), {palette(3)}, 4, "end");
    if (!skill && v == 0) panel.note("(give --skill to draw the exploration distribution)");
  }
  Range y = plan.feed_forward.size()
                ? Range::of(plan.feed_forward.reshaped()).include({0, 0}).padded(0.08)
                : Range{-1, 1};
  Panel& panel = figure.add_panel(panel_left(static_cast<int>(views.size())), kTop, kPanelWidth,
                                  kPanelHeight, Range::of(plan.t), y, "the superposed wrench",
                                  "t (s)", "feed-forward wrench");
  for (Eigen::Index c = 0; c < plan.feed_forward.cols(); ++c) {
    panel.line(plan.t, plan.feed_forward.col(c), {palette(static_cast<int>(c)), 1.0},
               wrench_label(plan.wrench[static_cast<std::size_t>(c)]));
  }
  if (plan.feed_forward.cols() == 0 || !plan.request.feed_forward)
    panel.note("no feed-forward wrench in this plan");
  return figure.svg();
}

std::string trace_figure(const records::Trace& trace) {
  Figure figure(figure_width(3), kFigureHeight,
                "trial " + std::filesystem::path(trace.name).stem().string() +
                    format(": %.1f s traced", trace.t[trace.t.size() - 1] - trace.t[0]));
  const Eigen::VectorXd t = trace.t.array() - trace.t[0];
  const Range time = Range::of(t);
  static const char* kForces[] = {"fx", "fy", "fz"};
  Range f = Range::of(trace.wrench.leftCols(3).reshaped())
                .include(Range::of(trace.command.leftCols(3).reshaped()));
  Panel& forces = figure.add_panel(panel_left(0), kTop, kPanelWidth, kPanelHeight, time,
                                   f.padded(0.05), "what the tool felt", "t (s)", "force (N)");
  for (int i = 0; i < 3; ++i) {
    forces.line(t, trace.wrench.col(i), {palette(i), 1.0}, std::string("measured ") + kForces[i]);
  }
  for (int i = 0; i < 3; ++i) {
    forces.line(t, trace.command.col(i), {palette(i), 1.0, 0.8, true},
                i == 0 ? "superposed (dashed)" : "");
  }
  forces.note("environment on the tool; superposed: the plan's feed-forward");

  const Eigen::VectorXd depth = (trace.pose.col(2).array() - trace.pose(0, 2)) * 1000;
  const Eigen::VectorXd setpoint_depth = (trace.setpoint.col(2).array() - trace.pose(0, 2)) * 1000;
  Panel& z = figure.add_panel(panel_left(1), kTop, kPanelWidth, kPanelHeight, time,
                              Range::of(depth).include(Range::of(setpoint_depth)).padded(0.08),
                              "how deep it went", "t (s)", "z from the start (mm)");
  z.line(t, depth, {palette(0), 1.2}, "tool");
  z.line(t, setpoint_depth, {palette(1), 1.0, 0.8, true}, "setpoint");

  const Eigen::VectorXd x = trace.pose.col(0) * 1000, y = trace.pose.col(1) * 1000;
  const Eigen::VectorXd sx = trace.setpoint.col(0) * 1000, sy = trace.setpoint.col(1) * 1000;
  Panel& path = figure.add_panel(panel_left(2), kTop, kPanelWidth, kPanelHeight,
                                 Range::of(x).include(Range::of(sx)).padded(0.05),
                                 Range::of(y).include(Range::of(sy)).padded(0.05), "where it went",
                                 "x (mm, base)", "y (mm, base)", true);
  path.line(sx, sy, {palette(1), 1.0, 0.8, true}, "setpoint");
  path.line(x, y, {palette(0), 1.2}, "tool");
  path.markers(point(x[0]), point(y[0]), {"#000000"}, 4, "start");
  path.markers(point(x[x.size() - 1]), point(y[y.size() - 1]), {palette(3)}, 4, "end");
  return figure.svg();
}

std::string dry_run_figure(const DryRunView& view) {
  Figure figure(figure_width(2), kFigureHeight, view.title);
  const Eigen::VectorXd x = view.path.col(0) * 1000, y = view.path.col(1) * 1000;
  Range xr = Range::of(x).include({view.origin.x() * 1000, view.origin.x() * 1000});
  Range yr = Range::of(y).include({view.origin.y() * 1000, view.origin.y() * 1000});
  // The box's bounded sides that lie near the plan (within a plan's span) are drawn.
  const auto near = [](double side, const Range& r) {
    return std::isfinite(side) && side > r.lo - r.span() && side < r.hi + r.span();
  };
  const Eigen::Vector2d lo = view.box_min * 1000, hi = view.box_max * 1000;
  for (const double side : {lo.x(), hi.x()})
    if (near(side, xr)) xr = xr.include({side, side});
  for (const double side : {lo.y(), hi.y()})
    if (near(side, yr)) yr = yr.include({side, side});
  xr = xr.padded(0.06);
  yr = yr.padded(0.06);
  Panel& path =
      figure.add_panel(panel_left(0), kTop, kPanelWidth, kPanelHeight, xr, yr,
                       "the plan over the fixture frame", "x (mm, base)", "y (mm, base)", true);
  const Style box{"#d62728", 1.2, 0.9, true};
  bool boxed = false;
  const auto side = [&](double ax, double ay, double bx, double by) {
    Eigen::VectorXd sx(2), sy(2);
    sx << ax, bx;
    sy << ay, by;
    path.line(sx, sy, box, boxed ? "" : "workspace box");
    boxed = true;
  };
  for (const double s : {lo.x(), hi.x()})
    if (near(s, xr)) side(s, yr.lo, s, yr.hi);
  for (const double s : {lo.y(), hi.y()})
    if (near(s, yr)) side(xr.lo, s, xr.hi, s);
  path.line(x, y, {palette(0), 1.2}, "plan");
  path.markers(point(view.origin.x() * 1000), point(view.origin.y() * 1000), {"#000000"}, 4,
               "search frame's origin");
  if (view.refused_at >= 0 && view.refused_at < x.size()) {
    path.markers(point(x[view.refused_at]), point(y[view.refused_at]), {"#d62728"}, 5,
                 "first waypoint refused");
  }
  path.note(view.verdict);

  const Eigen::Index walked = view.joints.rows();
  const Eigen::VectorXd t = walked > 0 ? Eigen::VectorXd(view.t.head(walked)) : view.t;
  Panel& joints = figure.add_panel(
      panel_left(1), kTop, kPanelWidth, kPanelHeight, Range::of(t).padded(0.02), {-110, 110},
      "the arm's joints along it", "t (s)", "of the range less the margin (%)");
  Eigen::VectorXd ends(2), limit(2);
  ends << t[0], t[walked > 0 ? walked - 1 : 0];
  for (const double at : {-100.0, 100.0}) {
    limit.setConstant(at);
    joints.line(ends, limit, {"#d62728", 1.0, 0.9, true}, at > 0 ? "limit" : "");
  }
  for (int j = 0; walked > 0 && j < static_cast<int>(view.joints.cols()); ++j) {
    const double usable = view.usable[static_cast<std::size_t>(j)];
    // The palette has six colours: A7, the tool's own turn, in black.
    joints.line(t, view.joints.col(j) * (100 / usable), {j < 6 ? palette(j) : "#000000", 1.1},
                "A" + std::to_string(j + 1));
  }
  if (walked == 0) joints.note("not walked through the arm (--no-arm-check)");
  return figure.svg();
}

std::string success_figure(const std::vector<SuccessGroup>& groups, const std::string& title) {
  Figure figure(figure_width(2), kFigureHeight, title);
  const double n = static_cast<double>(groups.size());
  const Range slots{0.4, std::max(1.0, n) + 0.6};
  // Headroom above the data for the legend (a row per group, top right).
  const double headroom = 1 / std::max(0.3, 1 - (n + 0.5) * 18 / kPanelHeight);
  Panel& rates =
      figure.add_panel(panel_left(0), kTop, kPanelWidth, kPanelHeight, slots, {0, 100 * headroom},
                       "success rate, 95 % Wilson interval", "group", "success (%)");
  Eigen::VectorXd ends(2), full(2);
  ends << slots.lo, slots.hi;
  full << 100, 100;
  rates.line(ends, full, {kGrey, 1.0, 1.0, true});
  double longest = 1;
  for (const SuccessGroup& g : groups) longest = std::max(longest, g.time_to_success_p90);
  Panel& times = figure.add_panel(panel_left(1), kTop, kPanelWidth, kPanelHeight, slots,
                                  {0, longest * headroom}, "time to success: median, p10-p90",
                                  "group", "time to success (s)");
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const SuccessGroup& g = groups[i];
    const double x = static_cast<double>(i + 1);
    const Style style{palette(static_cast<int>(i)), 2.5};
    Eigen::VectorXd xs(2), ys(2);
    xs << x, x;
    ys << 100 * g.low, 100 * g.high;
    rates.line(xs, ys, style);
    rates.markers(point(x), point(100 * g.rate), style, 5,
                  g.label + ": " + std::to_string(g.successes) + "/" + std::to_string(g.trials));
    if (g.successes > 0) {
      ys << g.time_to_success_p10, g.time_to_success_p90;
      times.line(xs, ys, style);
      times.markers(point(x), point(g.time_to_success_median), style, 5, g.label);
    }
  }
  rates.note("bars: where the true rate lies with 95 % confidence; dashed: 100 %");
  return figure.svg();
}

std::string success_time_figure(const std::vector<TimedGroup>& groups, const std::string& title,
                                const std::vector<BoundCurve>& bounds) {
  double longest = 1;
  for (const TimedGroup& g : groups) {
    for (double t : g.times_to_success) longest = std::max(longest, t);
  }
  const Range time{0, longest * 1.05};
  Figure figure(figure_width(1), kFigureHeight, title);
  Panel& panel =
      figure.add_panel(panel_left(0), kTop, kPanelWidth, kPanelHeight, time,
                       {0, 1.0 + 0.07 * static_cast<double>(groups.size() + bounds.size())}, "",
                       "time from the trial's start (s)", "fraction seated");
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    constexpr Eigen::Index kPoints = 200;
    Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(kPoints, 0, time.hi), y(kPoints);
    for (Eigen::Index k = 0; k < kPoints; ++k) y[k] = bounds[i].fraction(x[k]);
    Style style{i == 0 ? kGrey : "#555555", 1.5};
    style.dashed = true;
    panel.line(x, y, style, bounds[i].label);
  }
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const TimedGroup& g = groups[i];
    std::vector<double> times = g.times_to_success;
    std::sort(times.begin(), times.end());
    const double n = std::max(1u, g.trials);
    // A step per success, from 0 at the start to the final rate at the end.
    const auto steps = static_cast<Eigen::Index>(times.size());
    Eigen::VectorXd x(2 * steps + 2), y(2 * steps + 2);
    x[0] = 0;
    y[0] = 0;
    for (Eigen::Index k = 0; k < steps; ++k) {
      x[2 * k + 1] = x[2 * k + 2] = times[static_cast<std::size_t>(k)];
      y[2 * k + 1] = static_cast<double>(k) / n;
      y[2 * k + 2] = static_cast<double>(k + 1) / n;
    }
    x[2 * steps + 1] = time.hi;
    y[2 * steps + 1] = static_cast<double>(steps) / n;
    panel.line(x, y, {palette(static_cast<int>(i)), 2},
               g.label + ": " + std::to_string(times.size()) + "/" + std::to_string(g.trials));
  }
  return figure.svg();
}

std::string catch_map_figure(const std::vector<records::CatchCell>& cells, CatchCurves curves) {
  // Panels: force x feed-forward across, stiffness down; curves: the chosen dimension.
  auto curve_of = [curves](const records::CatchCell& c) {
    return curves == CatchCurves::kSpeed       ? c.speed_mm_s
           : curves == CatchCurves::kDirection ? c.direction_deg
                                               : c.angle_deg;
  };
  std::vector<std::pair<double, bool>> columns;
  std::vector<double> rows, lines;
  double widest = 0.5;
  for (const records::CatchCell& c : cells) {
    if (std::find(columns.begin(), columns.end(), std::pair{c.force_n, c.feed_forward}) ==
        columns.end())
      columns.emplace_back(c.force_n, c.feed_forward);
    if (std::find(rows.begin(), rows.end(), c.stiffness_n_m) == rows.end())
      rows.push_back(c.stiffness_n_m);
    if (std::find(lines.begin(), lines.end(), curve_of(c)) == lines.end())
      lines.push_back(curve_of(c));
    widest = std::max(widest, c.offset_mm);
  }
  std::sort(columns.begin(), columns.end());
  std::sort(rows.begin(), rows.end());
  std::sort(lines.begin(), lines.end());
  const char* pooled = curves == CatchCurves::kSpeed       ? "directions and angles pooled"
                       : curves == CatchCurves::kDirection ? "speeds and angles pooled"
                                                           : "directions and speeds pooled";
  const std::string part = cells.empty() ? "" : cells.front().scene + " " + cells.front().part;
  const double width = 230, height = 190, gap_x = 60, gap_y = 80;
  Figure figure(kLeft + static_cast<double>(columns.size()) * (width + gap_x),
                kTop + static_cast<double>(rows.size()) * (height + gap_y) + 20,
                "Catch map (" + part + "): P(seated) of a pass over the hole, " + pooled);
  const double headroom = 1.0 + 0.09 * static_cast<double>(lines.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      char title[96];
      std::snprintf(title, sizeof title, "%.0f N, %s, %.0f N/m across", columns[c].first,
                    columns[c].second ? "feed-forward" : "no feed-forward", rows[r]);
      Panel& panel = figure.add_panel(kLeft + static_cast<double>(c) * (width + gap_x),
                                      kTop + static_cast<double>(r) * (height + gap_y), width,
                                      height, {0, widest}, {0, headroom}, title,
                                      "offset from the axis (mm)", "P(seated)");
      for (std::size_t v = 0; v < lines.size(); ++v) {
        std::map<double, std::pair<int, int>> by_offset;  // offset -> caught, passes
        for (const records::CatchCell& cell : cells) {
          if (cell.force_n == columns[c].first && cell.feed_forward == columns[c].second &&
              cell.stiffness_n_m == rows[r] && curve_of(cell) == lines[v]) {
            by_offset[cell.offset_mm].first += cell.caught;
            by_offset[cell.offset_mm].second += cell.passes;
          }
        }
        Eigen::VectorXd x(static_cast<Eigen::Index>(by_offset.size())), y(x.size());
        Eigen::Index i = 0;
        for (const auto& [offset, counts] : by_offset) {
          x[i] = offset;
          y[i++] = counts.second ? static_cast<double>(counts.first) / counts.second : 0;
        }
        char label[32];
        std::snprintf(label, sizeof label, curves == CatchCurves::kSpeed ? "%g mm/s" : "%g deg",
                      lines[v]);
        const Style style{palette(static_cast<int>(v)), 1.8};
        panel.line(x, y, style, r == 0 && c == 0 ? label : "");
        panel.markers(x, y, style, 2.5);
      }
    }
  }
  return figure.svg();
}

}  // namespace seek::plot
