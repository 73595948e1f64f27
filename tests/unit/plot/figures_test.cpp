// seek's SVG figures: traces parse with errors that point at the field, and figures are
// deterministic, finite and complete.

#include "clients/plot/figures.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "services/base/error.h"
#include "services/planner/learn/fit_skill.h"
#include "services/planner/plan/planner.h"

namespace seek::plot {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const char* kHeader =
    "t,x,y,z,rz,setpoint_x,setpoint_y,setpoint_z,setpoint_rz,fx,fy,fz,tz,command_fx,command_fy,command_fz,command_tz,"
    "phase,fri_state,quality\n";

std::string trace_text(int rows) {
  std::string text = kHeader;
  for (int i = 0; i < rows; ++i) {
    const std::string t = std::to_string(0.01 * i), x = std::to_string(0.001 * i);
    text += t + "," + x + ",0,-" + x + ",0," + x + ",0,0,0,1,2,9,0,0.5,0.5,-10,0,running,2,3\n";
  }
  return text;
}

std::string error_of(const std::string& text) {
  try {
    parse_trace_csv(text, "trace.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TraceCsv, ReadsEveryBlock) {
  const Trace trace = parse_trace_csv(trace_text(5), "trace.csv");
  ASSERT_EQ(trace.t.size(), 5);
  EXPECT_DOUBLE_EQ(trace.pose(4, 0), 0.004);
  EXPECT_DOUBLE_EQ(trace.pose(4, 2), -0.004);
  EXPECT_DOUBLE_EQ(trace.setpoint(3, 0), 0.003);
  EXPECT_DOUBLE_EQ(trace.wrench(0, 2), 9);
  EXPECT_DOUBLE_EQ(trace.command(0, 2), -10);
}

TEST(TraceCsv, BadInputNamesTheFieldAndWhatWasExpected) {
  std::string text = trace_text(4);
  EXPECT_THAT(error_of("t,x\n0,1\n"), HasSubstr("trace.csv:1: no column 'y'"));
  EXPECT_THAT(error_of("t,x,bogus\n0,1,2\n"), HasSubstr("trace.csv:1: column 3 ('bogus'): unknown column"));
  EXPECT_THAT(error_of(std::string(kHeader) + "0,1\n"), HasSubstr("trace.csv:2: has 2 values; the header has 20"));
  std::string bad = text;
  bad.replace(bad.find("0.010000,"), 9, "0.000000,");  // the second row goes back in time
  EXPECT_THAT(error_of(bad), HasSubstr("trace.csv:3: column 1 (t): must be greater than the previous time"));
  bad = text;
  bad.replace(bad.find(",9,"), 3, ",nan,");
  EXPECT_THAT(error_of(bad), HasSubstr("trace.csv:2: column 12 (fz): 'nan' is not a finite number"));
  EXPECT_THAT(error_of(kHeader), HasSubstr("has 0 rows; a trace needs at least 2"));
}

// A two-coordinate skill fitted from two spirals, with a dynamics model.
learn::Skill spiral_skill(int motion) {
  std::vector<learn::Demonstration> demos;
  for (int d = 0; d < 2; ++d) {
    learn::Demonstration demo;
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
  const std::string t = trace_figure(parse_trace_csv(trace_text(50), "trace.csv"));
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
    EXPECT_THAT(std::string(e.what()), HasSubstr("skill.motion: has 1 coordinate(s); a figure needs at least two"));
  }
}

}  // namespace
}  // namespace seek::plot
