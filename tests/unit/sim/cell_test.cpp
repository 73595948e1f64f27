// The simulated cell's physics, on real MuJoCo. Every test also fails on any MuJoCo warning.
// The "physical checks" at the end are the behaviours the paper reports of its real LWR4+ cell
// (services/sim/README.md): a cell that cannot show them cannot tell strategies apart.

#include "services/sim/cell.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "services/planner/learn/fit_skill.h"
#include "services/sim/catch_map.h"
#include "services/sim/demonstrator.h"

namespace seek::sim {
namespace {

class CellTest : public ::testing::Test {
 protected:
  void TearDown() override {
    for (const auto& cell : cells_) EXPECT_EQ(cell->warnings(), 0) << "MuJoCo warned";
  }
  SimulationCell& make(SceneKind kind = SceneKind::kPeg) {
    SceneParameters p;
    p.kind = kind;
    cells_.push_back(std::make_unique<SimulationCell>(build_scene(p)));
    return *cells_.back();
  }
  std::vector<std::unique_ptr<SimulationCell>> cells_;
};

// Held at `at` in the plane with `stiffness`, pressed onto the surface with `press` N through a
// setpoint below it (as the agent presses).
ImpedanceTarget pressing(const ToolVector& at, double stiffness, double press) {
  ImpedanceTarget t;
  t.setpoint = at;
  t.stiffness = {stiffness, stiffness, 100, 20};
  t.setpoint[2] = -press / t.stiffness[2];
  t.damping_ratio = {0.7, 0.7, 0.7, 0.7};
  return t;
}

TEST_F(CellTest, AtRestNothingDrifts) {
  SimulationCell& cell = make();
  const ToolVector start(0.02, 0.01, 0.003, 0.1);
  cell.reset(start);
  ImpedanceTarget hold;
  hold.setpoint = start;
  hold.stiffness = {2000, 2000, 2000, 100};
  hold.damping_ratio = {0.8, 0.8, 0.8, 0.8};
  for (int i = 0; i < 2000; ++i) cell.step(hold, 0.001);
  EXPECT_LT((cell.pose() - start).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(cell.tilt().cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(CellTest, WithZeroStiffnessAndNoForceNothingMoves) {
  SimulationCell& cell = make();
  const ToolVector start(0.02, 0.01, 0.003, 0.0);
  cell.reset(start);
  ImpedanceTarget none;
  none.tilt_stiffness = 0;
  for (int i = 0; i < 2000; ++i) cell.step(none, 0.001);
  EXPECT_LT((cell.pose() - start).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(CellTest, TheArmsStaticFrictionStopsAWeakSpring) {
  // 5 mm from the setpoint: 100 N/m pulls 0.5 N < 3 N of static friction; 1000 N/m pulls 5 N.
  SimulationCell& cell = make();
  for (const auto& [stiffness, moves] : {std::pair{100.0, false}, std::pair{1000.0, true}}) {
    const ToolVector start(0.02, 0.0, 0.003, 0.0);
    cell.reset(start);
    ImpedanceTarget spring;
    spring.setpoint = start + ToolVector(0.005, 0, 0, 0);
    spring.stiffness = {stiffness, 0, 0, 0};
    spring.damping_ratio = {0.7, 0, 0, 0};
    for (int i = 0; i < 1000; ++i) cell.step(spring, 0.001);
    const double moved = cell.pose()[0] - start[0];
    if (moves) {
      EXPECT_GT(moved, 0.003) << stiffness;
    } else {
      EXPECT_LT(std::abs(moved), 5e-5) << stiffness;  // soft friction creeps microns, no more
    }
  }
}

TEST_F(CellTest, OnceSlidingTheArmNeedsLessForceThanToBreakAway) {
  // 2 N lies between the sliding (1.5 N) and the static (3 N) friction: from rest it holds; once
  // the tool moves it keeps moving (Stribeck).
  SimulationCell& cell = make();
  const ToolParameters& tool = cell.scene().tool;
  ASSERT_GT(tool.static_friction, 2.0);
  ASSERT_LT(tool.sliding_friction, 2.0);
  ImpedanceTarget push;
  push.added_wrench = {2.0, 0, 0, 0};
  const ToolVector start(0.02, 0.0, 0.003, 0.0);
  cell.reset(start);
  for (int i = 0; i < 500; ++i) cell.step(push, 0.001);
  EXPECT_LT(std::abs(cell.pose()[0] - start[0]), 5e-5) << "broke away below static friction";

  // A shove first (5 N for 50 ms), then the same 2 N.
  cell.reset(start);
  ImpedanceTarget shove = push;
  shove.added_wrench[0] = 5.0;
  for (int i = 0; i < 50; ++i) cell.step(shove, 0.001);
  const double shoved = cell.pose()[0];
  for (int i = 0; i < 500; ++i) cell.step(push, 0.001);
  EXPECT_GT(cell.pose()[0] - shoved, 0.005) << "stopped although above sliding friction";
}

// How far a 0.5 N sideways force (a sixth of the static friction) moves the tool in y in a
// second, while the setpoint drags it along x at 10 mm/s or holds it still.
double sideways_under_half_a_newton(SimulationCell& cell, bool sliding) {
  const ToolVector start(0.02, 0.0, 0.003, 0.0);
  cell.reset(start);
  ImpedanceTarget target;
  target.setpoint = start;
  target.stiffness = {1500, 0, 2000, 50};
  target.damping_ratio = {0.7, 0, 0.7, 0.7};
  target.added_wrench = {0, 0.5, 0, 0};
  for (int i = 0; i < 1000; ++i) {
    if (sliding) target.setpoint[0] = start[0] + 0.01 * 0.001 * i;
    cell.step(target, 0.001);
  }
  return cell.pose()[1] - start[1];
}

TEST_F(CellTest, AToolSlidingAlongXMovesSidewaysUnderASmallLateralForce) {
  // The arm's friction acts on the motion as a whole: while the tool slides along x, the
  // sideways force meets only the damping and moves it.
  EXPECT_GT(sideways_under_half_a_newton(make(), true), 0.002);
}

TEST_F(CellTest, AToolAtRestHoldsTheSameSmallLateralForce) {
  // At rest every joint of the arm sticks.
  EXPECT_LT(std::abs(sideways_under_half_a_newton(make(), false)), 5e-5);
}

TEST_F(CellTest, TheWristReadingBalancesThePressAndPenetrationIsFarBelowTheClearance) {
  SimulationCell& cell = make();
  const ToolVector start(0.015, 0.0, 0.0, 0.0);  // on the surface, away from the hole
  cell.reset(start);
  for (int i = 0; i < 1000; ++i) cell.step(pressing(start, 500, 12.0), 0.001);
  const Eigen::Matrix<double, 6, 1> w = cell.contact_wrench();
  EXPECT_NEAR(w[2], 12.0, 0.05);  // the surface pushes back up
  EXPECT_NEAR(w[0], 0.0, 0.05);
  // The clearance is 50 um on the radius; the press sinks the face into the surface by < 1 um.
  EXPECT_LT(-cell.pose()[2], 1e-6);
  EXPECT_GT(-cell.pose()[2], -1e-6);
}

TEST_F(CellTest, AFlatPegOverTheHoleSeatsAndOneOutsideTheChamfersDoesNot) {
  SimulationCell& cell = make();
  const Scene& scene = cell.scene();
  // Inside the catch radius (0.85 mm) the chamfers centre it; at 1.5 mm its face rests on the
  // surface beside the hole.
  for (const auto& [offset, seats] :
       {std::pair{0.0, true}, std::pair{0.0004, true}, std::pair{0.0015, false}}) {
    const ToolVector start(offset, 0.0, 0.0, 0.0);
    cell.reset(start);
    for (int i = 0; i < 1500; ++i) cell.step(pressing(start, 300, 10.0), 0.001);
    EXPECT_EQ(-cell.pose()[2] >= scene.engagement_depth, seats) << offset;
  }
}

TEST_F(CellTest, ThePlugNeedsPositionAndAngle) {
  SimulationCell& cell = make(SceneKind::kSocket);
  const double depth = cell.scene().engagement_depth;
  for (const auto& [rz, seats] : {std::pair{0.0, true}, std::pair{0.6, false}}) {
    const ToolVector start(0.0, 0.0, 0.0, rz);
    cell.reset(start);
    for (int i = 0; i < 1500; ++i) cell.step(pressing(start, 300, 10.0), 0.001);
    EXPECT_EQ(-cell.pose()[2] >= depth, seats) << rz;
  }
}

TEST_F(CellTest, TheDemonstratorsRecordingsFitASkill) {
  SimulationCell& cell = make();
  TeacherOptions teacher;
  std::vector<Demonstration> demos;
  for (int i = 0; i < 2; ++i) {
    DemonstrationResult r =
        demonstrate(cell, ToolVector(0.008 * (i ? -1 : 1), 0.004, 0, 0), false, teacher, 5 + i);
    EXPECT_TRUE(r.inserted) << "teacher " << i << " gave up after " << r.time << " s";
    r.demonstration.name = "teacher" + std::to_string(i);
    demos.push_back(std::move(r.demonstration));
  }
  learn::FitOptions options;
  options.motion = {Channel::kX, Channel::kY};
  options.wrench = {Channel::kFx, Channel::kFy};
  const learn::Skill skill = learn::fit_skill(demos, options);
  // The search spans millimetres; friction shows up as a wrench against the motion.
  EXPECT_GT(std::sqrt(skill.exploration.mixture.components[0].covariance(0, 0)), 0.001);
  const learn::GaussianMixtureRegression dynamics(skill.dynamics.joint, 2);
  EXPECT_GT(dynamics.mean(Eigen::Vector2d(0.01, 0))[0], 0.3);
}

// ---- The physical checks ----

// Path length of the tool in the plane over a run of steps.
class PathMeter {
 public:
  explicit PathMeter(const ToolVector& start) : last_(start.head<2>()) {}
  void add(const ToolVector& pose) {
    length_ += (pose.head<2>() - last_).norm();
    last_ = pose.head<2>();
  }
  double length() const { return length_; }

 private:
  Eigen::Vector2d last_;
  double length_ = 0;
};

TEST_F(CellTest, PlayingARecordedWrenchBackInPureForceControlBarelyMovesTheTool) {
  // The paper: "feeding a Cartesian wrench profile recorded from a demonstration to the robot in
  // pure force control did not produce any meaningful results" - static friction in the joints.
  // The wrist sensor recorded the contact's friction against the hand; played back with no
  // stiffness, that force (and the press) is all the arm gets, and its own friction holds it.
  SimulationCell& cell = make();
  const ToolVector start(0.03, 0.0, 0.0, 0.0);
  TeacherOptions teacher;
  teacher.max_time = 20;
  const DemonstrationResult demo = demonstrate(cell, start, false, teacher, 11);
  const Demonstration& d = demo.demonstration;
  PathMeter demonstrated(start);
  for (Eigen::Index i = 0; i < d.samples(); ++i) {
    demonstrated.add(ToolVector(d.values(i, 0), d.values(i, 1), 0, 0));
  }

  cell.reset(start);
  PathMeter played(start);
  // No stiffness in the plane; pressed as the teacher pressed, through a setpoint below.
  ImpedanceTarget force_control = pressing(start, 0, teacher.press_force);
  for (Eigen::Index i = 0; i < d.samples(); ++i) {
    // Columns x y z fx fy fz: the contact pushed (fx, fy); the arm now pushes the opposite.
    force_control.added_wrench = {-d.values(i, 3), -d.values(i, 4), 0, 0};
    cell.step(force_control, teacher.sample_period);
    played.add(cell.pose());
  }
  ASSERT_GT(demonstrated.length(), 0.02);
  EXPECT_LT(played.length(), 0.1 * demonstrated.length())
      << "played " << played.length() << " m of the demonstration's " << demonstrated.length();
}

TEST_F(CellTest, FeedForwardTracksThePlanBetterAndNeitherTracksItExactly) {
  // A straight pass over the surface at 10 mm/s with the agent's motion-aligned stiffness,
  // pressed with 10 N. The feed-forward is what a learned dynamics model predicts: the contact's
  // friction, which the wrist sensor sees. The arm's own friction it does not see.
  SimulationCell& cell = make();
  const double speed = 0.01, press = 10, duration = 2.0;
  const auto mean_lag = [&](bool feed_forward) {
    const ToolVector start(0.015, -0.01, 0, 0);
    cell.reset(start);
    ImpedanceTarget t = pressing(start, 0, press);
    t.stiffness.head<2>() << 300, 1500;  // along y
    if (feed_forward) t.added_wrench[1] = SceneParameters{}.friction * press;
    double lag = 0;
    int samples = 0;
    for (double time = 0; time < duration; time += 0.001) {
      t.setpoint[1] = start[1] + speed * time;
      cell.step(t, 0.001);
      if (time > 0.5) {  // past the start-up
        lag += (t.setpoint.head<2>() - cell.pose().head<2>()).norm();
        ++samples;
      }
    }
    return lag / samples;
  };
  const double without = mean_lag(false), with = mean_lag(true);
  EXPECT_LT(with, 0.7 * without) << "with " << with << " m, without " << without << " m";
  EXPECT_GT(with, 0.0005) << "the arm's friction should still leave a lag";
}

TEST_F(CellTest, HighStiffnessAcrossHoldsThePegOffTheHoleWhereCompliantLetsItSink) {
  // The paper: without compliance across the motion, the peg "was more likely to slide by close
  // to the hole but not sink in". Here the limit of a pass: the setpoint holds the peg 0.75 mm
  // off the axis, inside the chamfers. Compliant across, the chamfer centres it and it seats;
  // at the LWR's top stiffness the spring holds it on the chamfer.
  SimulationCell& cell = make();
  const Scene& scene = cell.scene();
  for (const auto& [stiffness, seats] : {std::pair{300.0, true}, std::pair{5000.0, false}}) {
    const ToolVector start(0.00075, 0, 0, 0);
    cell.reset(start);
    for (int i = 0; i < 1500; ++i) cell.step(pressing(start, stiffness, 10.0), 0.001);
    EXPECT_EQ(-cell.pose()[2] >= scene.engagement_depth, seats) << stiffness << " N/m";
  }
}

TEST_F(CellTest, AFasterPassSlidesPastMoreOften) {
  // From the catch map's protocol: passes over the hole at offsets inside the catch radius.
  SimulationCell& cell = make();
  CatchMapOptions options;
  const auto caught = [&](double speed) {
    int n = 0;
    for (double offset : {0.0, 0.00025, 0.0005, 0.00075}) {
      for (int d = 0; d < 4; ++d) {
        n += catch_pass(cell, options, offset, speed, 20, 300, true, std::numbers::pi / 2 * d,
                        0.00037 * d);
      }
    }
    return n;
  };
  EXPECT_GT(caught(0.005), caught(0.02));
}

// Where the tool's own path runs during a catch-map pass (the map's offset is the commanded
// line's, as a plan's path is): the tool's offset from the hole's axis across the pass when it
// is 2 mm short of the axis, and when it starts to drop (1 if it never does); and whether the
// pass seated.
struct PassPath {
  double lateral_before = 1, lateral_at_drop = 1;
  bool seated = false;
};
PassPath pass_path(SimulationCell& cell, double offset, double direction, double force) {
  const CatchMapOptions o;
  const double speed = 0.01, stiffness = 300;
  const Eigen::Vector2d along(std::cos(direction), std::sin(direction));
  const Eigen::Vector2d across(-along.y(), along.x());
  const Eigen::Vector2d start = -along * (o.chord / 2) + across * offset;
  cell.reset(ToolVector(start.x(), start.y(), 0, 0));
  ImpedanceTarget t;  // as catch_pass commands it, with the feed-forward
  const double extra = o.stiffness_along - stiffness;
  t.stiffness = {stiffness + extra * along.x() * along.x(),
                 stiffness + extra * along.y() * along.y(), o.stiffness_z, o.stiffness_rz};
  t.damping_ratio = {0.7, 0.7, 0.7, 0.7};
  t.setpoint = ToolVector(start.x(), start.y(), -force / o.stiffness_z, 0);
  t.added_wrench.head<2>() = along * (0.3 * force);
  PassPath path;
  for (int i = 0; i < 2500; ++i) {
    t.setpoint.head<2>() = start + along * std::min(i * 0.001 * speed, o.chord);
    cell.step(t, 0.001);
    const Eigen::Vector2d at = cell.pose().head<2>();
    if (path.lateral_before == 1 && at.dot(along) >= -0.002)
      path.lateral_before = std::abs(at.dot(across));
    if (path.lateral_at_drop == 1 && cell.pose()[2] < -0.00002) path.lateral_at_drop = at.norm();
  }
  path.seated = -cell.pose()[2] >= cell.scene().engagement_depth;
  return path;
}

TEST_F(CellTest, AtTwentyNewtonsALineOneMillimetreOffSeatsOnlyOnceTheToolIsInsideTheZone) {
  // The catch map's 20 N catches at 1.0 mm lie beyond the 0.85 mm geometric catch zone of a
  // level peg only in the commanded line's offset. In the last millimetre before the axis the
  // tool moves 0.15-0.2 mm towards it (300 N/m across resists with 0.3 N at 1 mm, and the arm's
  // friction no longer holds an idle axis), and it starts to drop only inside the zone.
  SimulationCell& cell = make();
  const PassPath path = pass_path(cell, 0.001, 0, 20);
  EXPECT_TRUE(path.seated);
  EXPECT_GT(path.lateral_before, 0.0009);
  EXPECT_LT(path.lateral_at_drop, cell.scene().catch_radius);
}

TEST_F(CellTest, APassAtAnAngleToTheAxesRunsOffItsCommandedLine) {
  // FRI's Cartesian stiffness is diagonal in the base frame, so stiff-along, compliant-across
  // can only be projected onto x and y (search_controller.h). Along 0 and 45 degrees the
  // friction's lag lies along the motion; at 22.5 degrees it shears the tool sideways off the
  // commanded line (the arm's 1.5 N the feed-forward does not cancel: about 0.7 mm).
  SimulationCell& cell = make();
  const double degree = std::numbers::pi / 180;
  EXPECT_LT(pass_path(cell, 0, 0, 10).lateral_before, 0.0001);
  EXPECT_LT(pass_path(cell, 0, 45 * degree, 10).lateral_before, 0.0001);
  EXPECT_GT(pass_path(cell, 0, 22.5 * degree, 10).lateral_before, 0.0003);
}

TEST_F(CellTest, APegThatEntersTiltedSticksPartwayIn) {
  // Held at 20 mrad by a stiff wrist, the peg wedges between the bore's two sides before the
  // engagement depth (the clearance over the tilt: 0.1 mm / 0.02 = 5 mm of entry); a
  // compliant wrist lets the bore straighten it and it seats.
  SimulationCell& cell = make();
  const Scene& scene = cell.scene();
  for (const auto& [tilt_stiffness, seats] : {std::pair{300.0, false}, std::pair{5.0, true}}) {
    const Eigen::Vector2d tilt(0, 0.02);
    cell.reset(ToolVector(0, 0, 0.0005, 0), tilt);
    ImpedanceTarget t = pressing(ToolVector(0, 0, 0, 0), 300, 20.0);
    t.tilt_setpoint = tilt;
    t.tilt_stiffness = tilt_stiffness;
    double deepest = 0;
    for (int i = 0; i < 2000; ++i) {
      cell.step(t, 0.001);
      deepest = std::max(deepest, -cell.pose()[2]);
    }
    if (seats) {
      EXPECT_GE(deepest, scene.engagement_depth) << tilt_stiffness;
    } else {
      EXPECT_GT(deepest, scene.entry_depth + 0.001) << "it should enter";
      EXPECT_LT(deepest, scene.engagement_depth) << "and stick before it seats";
    }
  }
}

}  // namespace
}  // namespace seek::sim
