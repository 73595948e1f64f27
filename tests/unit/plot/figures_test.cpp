// seek's SVG figures are deterministic, finite and complete.

#include "services/plot/figures.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <sstream>

#include "services/base/error.h"
#include "services/planner/learn/fit_skill.h"
#include "services/planner/plan/planner.h"
#include "services/records/trace_csv.h"

namespace seek::plot {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A trace of `rows` samples, written as seek-agent writes one.
std::string trace_text(int rows) {
  std::ostringstream out;
  records::write_trace_header(out);
  for (int i = 0; i < rows; ++i) {
    records::TraceRow row;
    row.t = 0.01 * i;
    row.pose = {0.001 * i, 0, -0.001 * i, 0};
    row.setpoint = {0.001 * i, 0, 0, 0};
    row.wrench = {1, 2, 9, 0};
    row.command = {0.5, 0.5, -10, 0};
    row.phase = "running";
    records::write_trace_row(out, row);
  }
  return out.str();
}

// A two-coordinate skill fitted from two spirals, with a dynamics model.
learn::Skill spiral_skill(int motion) {
  std::vector<Demonstration> demos;
  for (int d = 0; d < 2; ++d) {
    Demonstration demo;
    demo.name = "spiral" + std::to_string(d);
    demo.channels = {Channel::kX, Channel::kY, Channel::kZ};
    demo.channels.resize(static_cast<std::size_t>(motion));
    demo.channels.push_back(Channel::kFx);
    demo.channels.push_back(Channel::kFy);
    const int n = 400;
    demo.t = Eigen::VectorXd::LinSpaced(n, 0, 8);
    demo.values.resize(n, static_cast<Eigen::Index>(demo.channels.size()));
    for (int i = 0; i < n; ++i) {
      const double a = 0.05 * i + d, r = 0.00004 * i;
      Eigen::VectorXd row(demo.values.cols());
      row.setZero();
      row[0] = r * std::cos(a);
      row[1] = r * std::sin(a);
      if (motion == 3) row[2] = -0.00001 * i * (1 + d);
      row[motion] = -std::sin(a);
      row[motion + 1] = std::cos(a);
      demo.values.row(i) = row.transpose();
    }
    demos.push_back(demo);
  }
  learn::FitOptions options;
  options.motion = {Channel::kX, Channel::kY, Channel::kZ};
  options.motion.resize(static_cast<std::size_t>(motion));
  options.wrench = {Channel::kFx, Channel::kFy};
  return learn::fit_skill(demos, options);
}

TEST(Figures, AreDeterministicFiniteAndWellFormed) {
  const learn::Skill skill = spiral_skill(2);
  plan::PlanRequest request;
  request.include_itinerary = true;
  request.seed = 3;
  const plan::SearchPlan search = plan::make_plan(skill, request);
  const std::string a = skill_figure(skill, {}, {});
  const std::string p = plan_figure(search, &skill);
  const std::string t = trace_figure(records::parse_trace_csv(trace_text(50), "trace.csv"));
  for (const std::string* svg : {&a, &p, &t}) {
    EXPECT_THAT(*svg, HasSubstr("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    EXPECT_THAT(*svg, HasSubstr("</svg>\n"));
    EXPECT_THAT(*svg, Not(HasSubstr("nan")));
    EXPECT_THAT(*svg, Not(HasSubstr("inf")));
  }
  EXPECT_THAT(a, HasSubstr("how hard they pushed while moving"));
  EXPECT_THAT(p, HasSubstr("sampled points"));
  EXPECT_THAT(p, HasSubstr("feed-forward fx,fy"));
  EXPECT_EQ(a, skill_figure(skill, {}, {}));
  EXPECT_EQ(p, plan_figure(search, &skill));
}

// The dry run's figure: a 10 mm line, the box bounded on the right only (its other sides
// unbounded, not drawn), a refusal at waypoint 40 of 50 with the joints walked up to it.
TEST(Figures, TheDryRunFigureDrawsTheBoxsBoundedSidesAndMarksARefusal) {
  DryRunView view;
  view.title = "trial 1, plan abc";
  view.t = Eigen::VectorXd::LinSpaced(50, 0, 4.9);
  view.path.resize(50, 2);
  view.path.col(0) = Eigen::VectorXd::LinSpaced(50, 0.54, 0.55);
  view.path.col(1).setZero();
  view.origin = {0.54, 0};
  view.box_min = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  view.box_max = {0.548, std::numeric_limits<double>::infinity()};
  view.joints = Eigen::MatrixXd::Zero(41, 7);
  view.joints.col(6) = Eigen::VectorXd::LinSpaced(41, 0, -2.88);
  view.usable.assign(7, 2.8);
  view.refused_at = 40;
  view.verdict = "refused at waypoint 40: joint range of A7";
  const std::string svg = dry_run_figure(view);
  EXPECT_THAT(svg, HasSubstr("the plan over the fixture frame"));
  EXPECT_THAT(svg, HasSubstr("workspace box"));
  EXPECT_THAT(svg, HasSubstr("first waypoint refused"));
  EXPECT_THAT(svg, HasSubstr("refused at waypoint 40: joint range of A7"));
  EXPECT_THAT(svg, HasSubstr(">A7<"));
  EXPECT_THAT(svg, Not(HasSubstr("nan")));
  EXPECT_THAT(svg, Not(HasSubstr("inf")));
  EXPECT_EQ(svg, dry_run_figure(view));
  // Not walked (--no-arm-check): the joints' panel says so.
  view.joints.resize(0, 7);
  view.refused_at = -1;
  EXPECT_THAT(dry_run_figure(view), HasSubstr("not walked through the arm"));
}

TEST(Figures, SuccessFigureLabelsEveryGroupAndSkipsTimesWithoutSuccesses) {
  std::vector<SuccessGroup> groups(3);
  groups[0] = {"tshix 300", 17, 20, 0.85, 0.64, 0.95, 12.5, 3.0, 40.0};
  groups[1] = {"ergodic", 20, 20, 1.0, 0.84, 1.0, 8.0, 1.0, 30.0};
  groups[2] = {"random walk", 0, 15, 0.0, 0.0, 0.2, 0, 0, 0};
  const std::string svg = success_figure(groups, "success by planner");
  EXPECT_THAT(svg, HasSubstr("tshix 300: 17/20"));
  EXPECT_THAT(svg, HasSubstr("random walk: 0/15"));
  EXPECT_THAT(svg, HasSubstr("success by planner"));
  EXPECT_THAT(svg, Not(HasSubstr("nan")));
  EXPECT_EQ(svg, success_figure(groups, "success by planner"));
  // One group, and none: still a well-formed figure.
  EXPECT_THAT(success_figure({groups[0]}, "one"), HasSubstr("</svg>"));
  EXPECT_THAT(success_figure({}, "none"), HasSubstr("</svg>"));
}

TEST(Figures, ThreeDimensionalSkillsGetAnXzView) {
  const learn::Skill skill = spiral_skill(3);
  const std::string svg = skill_figure(skill, {}, {});
  EXPECT_THAT(svg, HasSubstr(">z (mm)<"));
  EXPECT_THAT(svg, Not(HasSubstr("nan")));
}

TEST(Figures, AOneCoordinateSkillIsAClearError) {
  learn::Skill skill = spiral_skill(2);
  skill.motion.resize(1);
  try {
    skill_figure(skill, {}, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()),
                HasSubstr("skill.motion: has 1 coordinate(s); a figure needs at least two"));
  }
}

}  // namespace
}  // namespace seek::plot
