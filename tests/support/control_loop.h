#pragma once
// The agent's trial runner closed around an in-process seek-sim controller (no sockets): a
// deterministic loop for control tests. FixedIo allocates nothing after construction.

#include <array>
#include <functional>
#include <memory>
#include <optional>

#include "robot_agent/control/trial_runner.h"
#include "services/sim/campaign.h"

namespace seek::testing {

class FixedIo : public control::TrialIo {
 public:
  void request_plan(const control::PlanRequest& request) override {
    last_request = request;
    ++requests;
  }
  // A plan offered without a trial answers the latest request, as a plan client's would.
  control::ExecutablePlan* take_plan() override {
    if (next >= count) return nullptr;
    control::ExecutablePlan* plan = plans[static_cast<size_t>(next++)];
    if (plan->trial == 0) {
      plan->trial = last_request.trial;
      plan->continuation = last_request.continuation;
    }
    // As the plan client walks a plan it fetched (this allocates: only tests that set it).
    if (arm) control::walk_through_arm(last_request, *arm, plan);
    return plan;
  }
  bool planner_gave_up(int) override { return gave_up; }
  void retire_plan(control::ExecutablePlan*) override { ++retired; }
  void event(const control::TrialEvent& e) override {
    if (event_count < static_cast<int>(events.size()))
      events[static_cast<size_t>(event_count++)] = e;
  }
  void record(const control::RecordingSample& sample) override {
    ++samples;
    last_sample = sample;
  }
  // Plans are offered in order; the test owns them.
  void offer(control::ExecutablePlan* plan) { plans[static_cast<size_t>(count++)] = plan; }
  const control::TrialEvent* outcome() const {
    for (int i = event_count - 1; i >= 0; --i) {
      if (events[static_cast<size_t>(i)].kind == control::TrialEvent::Kind::kOutcome)
        return &events[static_cast<size_t>(i)];
    }
    return nullptr;
  }

  std::array<control::ExecutablePlan*, 8> plans{};
  int count = 0, next = 0, requests = 0, retired = 0, event_count = 0, samples = 0;
  bool gave_up = false;
  std::optional<kinematics::PathLimits> arm;  // walk each plan through the arm when taken
  control::PlanRequest last_request;
  std::array<control::TrialEvent, 64> events{};
  control::RecordingSample last_sample;
};

// A straight plan from the search-frame origin to `to` in `duration`, waypoints every 10 ms.
inline std::unique_ptr<control::ExecutablePlan> straight_plan(
    const control::ToolVector& to, double duration,
    const control::ToolVector& from = control::ToolVector::Zero()) {
  const auto n = static_cast<Eigen::Index>(duration / 0.01) + 1;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0, duration);
  control::ExecutablePlan::Matrix pose(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(n - 1);
    pose.row(i) = ((1 - s) * from + s * to).transpose();
  }
  auto plan = std::make_unique<control::ExecutablePlan>(
      t, pose, control::ExecutablePlan::Matrix::Zero(n, 4), false);
  plan->seed = 7;
  return plan;
}

struct ControlLoop {
  ControlLoop(const sim::CampaignOptions& campaign, const control::TrialSettings& trial,
              const control::ControllerSettings& controller = {}, sim::SceneParameters scene = {})
      : cell(sim::build_scene(scene)),
        krc(cell, 0.001),
        program(cell.scene(), campaign),
        runner(controller, control::CommandLimits{}, trial, io) {}

  // One period; `answer` false drops the remote's answer.
  void cycle(bool answer = true) {
    cycle_around([](auto&& runner_cycle) { runner_cycle(); }, answer);
  }
  // One period, the runner's own cycle called through `around` (which may, say, count the
  // allocations in it).
  template <typename Around>
  void cycle_around(Around&& around, bool answer = true) {
    fri::Measurement m;
    krc.measure(&m, ++sequence, time);
    state = control::robot_state_of(m);
    if (sensor) sensor(state);
    fri::Command c;
    around([&] { control::encode(runner.cycle(state, 0.001), state.pose[3], &c); });
    c.header.reflected_sequence = m.header.send_sequence;
    // Jumps matter in command mode (in monitor mode the controller ignores the setpoint).
    const control::ToolVector setpoint = control::tool_pose_of(c.cartesian_pose);
    if (state.fri_state == fri::State::kCommand && was_commanding) {
      max_setpoint_step =
          std::max(max_setpoint_step, (setpoint.head<3>() - last_setpoint.head<3>()).norm());
    }
    was_commanding = state.fri_state == fri::State::kCommand;
    last_setpoint = setpoint;
    if (!control::tool_pose_of(c.cartesian_pose).allFinite()) finite = false;
    time += 0.001;
    krc.advance(answer ? &c : nullptr, time - 0.0009);
    program.tick(krc);
  }
  // Cycles until the runner has reported an outcome (true) or `limit` cycles pass.
  bool run_trial(int limit) {
    const int before = outcomes();
    for (int i = 0; i < limit; ++i) {
      cycle();
      if (outcomes() > before) return true;
    }
    return false;
  }
  int outcomes() const {
    int n = 0;
    for (int i = 0; i < io.event_count; ++i)
      n += io.events[static_cast<size_t>(i)].kind == control::TrialEvent::Kind::kOutcome;
    return n;
  }

  FixedIo io;
  sim::SimulationCell cell;
  sim::KrcController krc;
  sim::RobotProgram program;
  control::TrialRunner runner;
  control::RobotState state;
  // A fault of the robot's own sensors (not of the link): changes what the runner measures.
  std::function<void(control::RobotState&)> sensor;
  std::uint16_t sequence = 0;
  double time = 0;
  control::ToolVector last_setpoint = control::ToolVector::Zero();
  double max_setpoint_step = 0;
  bool was_commanding = false;
  bool finite = true;
};

}  // namespace seek::testing
