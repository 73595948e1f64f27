// The wrist sensor's offset against the in-process controller and physics: seek-sim's sensor
// model (services/sim/wrist_sensor.h) reads the tool's weight, an offset and noise; the agent
// tares before each touch. Each test states what an untared or tared offset does and asserts
// it. The plan slides the tool over the flat fixture, 30 mm from the hole.

#include <gtest/gtest.h>

#include "robot_agent/control/trial_runner.h"
#include "services/sim/krc.h"
#include "tests/support/control_loop.h"

namespace seek::control {
namespace {

using testing::ControlLoop;
using testing::straight_plan;

struct Trial {
  fri::TrialOutcome outcome;
  double contact_height;  // m, base z
  bool tared;
  ToolVector tare;
  double start_z;  // m, base z where command mode began
  double lowest;   // m: how far below its start the tool went
};

// One trial of a 12 mm plan over 4 s, the sensor read through `model`.
Trial run(const sim::WristSensorModel& model, TrialSettings settings = {}) {
  sim::CampaignOptions campaign;
  campaign.trials = 1;
  campaign.start_centre = {-0.03, 0};
  campaign.start_radius = 0;
  settings.max_continuations = 0;
  ControlLoop loop(campaign, settings);
  loop.krc.set_wrist_sensor(sim::WristSensor(model, 11));
  auto plan = straight_plan(ToolVector(0.012, 0, 0, 0), 4.0);
  loop.io.offer(plan.get());
  double start_z = 0, lowest = 0;
  bool started = false;
  loop.sensor = [&](RobotState& s) {
    if (s.fri_state != fri::State::kCommand) return;
    if (!started) start_z = s.pose[2];
    started = true;
    lowest = std::max(lowest, start_z - s.pose[2]);
  };
  EXPECT_TRUE(loop.run_trial(20000));
  const TrialEvent* e = loop.io.outcome();
  EXPECT_EQ(loop.cell.warnings(), 0);
  return {e->outcome, e->contact_height, e->tared, e->tare, start_z, lowest};
}

TrialSettings untared() {
  TrialSettings s;
  s.tare.enabled = false;
  return s;
}

const Trial& ideal() {
  static const Trial trial = run({});
  return trial;
}

TEST(WristSensor, AnIdealSensorTaresToNothingAndThePlanRunsOut) {
  EXPECT_EQ(ideal().outcome, fri::TrialOutcome::kPlanExhausted);
  EXPECT_TRUE(ideal().tared);
  EXPECT_LT(ideal().tare.norm(), 1e-6);
}

// A 0.5 kg tool (a peg on its adapter) reads -4.9 N along z, with an offset of the zero and
// the Mini45's noise on top: the tare takes all but the noise, and the trial runs as with an
// ideal sensor, touching the same surface.
TEST(WristSensor, TheToolsWeightAndTheZerosOffsetAreTaredAway) {
  sim::WristSensorModel model;
  model.tool_mass = 0.5;
  model.bias = Eigen::Vector3d(1.0, -2.0, 0.5);
  model.noise = 0.07;
  const Trial t = run(model);
  EXPECT_EQ(t.outcome, fri::TrialOutcome::kPlanExhausted);
  ASSERT_TRUE(t.tared);
  EXPECT_NEAR(t.tare[0], 1.0, 0.05);
  EXPECT_NEAR(t.tare[1], -2.0, 0.05);
  EXPECT_NEAR(t.tare[2], 0.5 - 0.5 * 9.80665, 0.05);
  EXPECT_NEAR(t.contact_height, ideal().contact_height, 1e-4);
}

// An upward offset above the touch force (2 N) reads as a surface in the air: untared, the
// trial "touches" where it starts and measures every depth from there; tared, it finds the
// surface below.
TEST(WristSensor, AnUntaredOffsetMovesTheTouchedHeight) {
  sim::WristSensorModel model;
  model.bias = Eigen::Vector3d(0, 0, 3.0);
  const Trial untared_trial = run(model, untared());
  const Trial tared_trial = run(model);
  // The program starts the tool 0.5 mm above the surface: untared, that is the "surface".
  EXPECT_GT(untared_trial.contact_height - ideal().contact_height, 0.0004)
      << "untared " << untared_trial.contact_height << " m, ideal " << ideal().contact_height;
  EXPECT_NEAR(untared_trial.contact_height, untared_trial.start_z, 1e-4);  // where it began
  EXPECT_NEAR(tared_trial.contact_height, ideal().contact_height, 1e-4);
}

// A sideways offset above the cell's force limit: untared, the trial ends at the force limit
// in free space; tared, the plan runs out.
TEST(WristSensor, AnUntaredOffsetTripsTheForceLimitATaredOneDoesNot) {
  sim::WristSensorModel model;
  model.bias = Eigen::Vector3d(25, 0, 0);
  TrialSettings limited;
  limited.force_limit = 20;
  TrialSettings limited_untared = limited;
  limited_untared.tare.enabled = false;
  EXPECT_EQ(run(model, limited_untared).outcome, fri::TrialOutcome::kForceLimit);
  EXPECT_EQ(run(model, limited).outcome, fri::TrialOutcome::kPlanExhausted);
}

// A reading that never holds steady (2 N of noise against the 0.5 N allowed) is no ground for
// a tare: the trial ends as a sensor fault before the tool moves.
TEST(WristSensor, AReadingThatNeverHoldsSteadyEndsTheTrialBeforeAnyMotion) {
  sim::WristSensorModel model;
  model.noise = 2.0;
  const Trial t = run(model);
  EXPECT_EQ(t.outcome, fri::TrialOutcome::kSensorFault);
  EXPECT_FALSE(t.tared);
  EXPECT_LT(t.lowest, 0.0001);
}

// A trial timeout shorter than the tare's patience ends an unsteady trial at the timeout,
// while it is still taring: taring never outlasts the trial.
TEST(WristSensor, TaringEndsAtTheTrialTimeout) {
  sim::WristSensorModel model;
  model.noise = 2.0;
  TrialSettings settings;
  settings.trial_timeout = 0.5;
  const Trial t = run(model, settings);
  EXPECT_EQ(t.outcome, fri::TrialOutcome::kTimeout);
  EXPECT_FALSE(t.tared);
}

}  // namespace
}  // namespace seek::control
