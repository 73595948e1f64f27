#include "robot_agent/control/types.h"

#include <cmath>

namespace seek::control {

RobotState robot_state_of(const fri::Measurement& m) {
  RobotState s;
  s.time = m.interface.timestamp;
  s.sample_period = m.interface.desired_command_period;
  s.fri_state = m.interface.state;
  s.quality = m.interface.quality;
  s.pose = tool_pose_of(m.measured_cartesian_pose);
  s.commanded = tool_pose_of(m.commanded_cartesian_pose);
  // estExtTcpFT is in the tool frame: rotate forces and torques into base axes.
  const auto& w = m.estimated_external_wrench;  // [Fx Fy Fz Tz Ty Tx]
  s.wrench << turned({w[0], w[1]}, s.pose[3]), w[2], w[3];
  for (int j = 0; j < fri::kJoints; ++j)
    s.joints[static_cast<std::size_t>(j)] = m.measured_joint_position[static_cast<std::size_t>(j)];
  s.program = static_cast<fri::ProgramState>(m.krl.ints[fri::krl::kProgramState]);
  s.trial = m.krl.ints[fri::krl::kTrial];
  s.trials = m.krl.ints[fri::krl::kTrials];
  s.campaign = m.krl.ints[fri::krl::kCampaign];
  s.drives_on = m.robot.power != 0;
  s.error = m.robot.error;
  return s;
}

void encode(const CycleAnswer& answer, double measured_rz, fri::Command* out) {
  const ImpedanceCommand& command = answer.command;
  out->flags = fri::flags::kCartesianImpedance;
  out->cartesian_pose = frame_of(command.setpoint);
  out->cartesian_stiffness = {
      static_cast<float>(command.stiffness[0]),   static_cast<float>(command.stiffness[1]),
      static_cast<float>(command.stiffness[2]),   static_cast<float>(command.stiffness[3]),
      static_cast<float>(command.stiffness_tilt), static_cast<float>(command.stiffness_tilt)};
  out->cartesian_damping = {
      static_cast<float>(command.damping[0]), static_cast<float>(command.damping[1]),
      static_cast<float>(command.damping[2]), static_cast<float>(command.damping[3]),
      static_cast<float>(command.damping[3]), static_cast<float>(command.damping[3])};
  // Base-axis force into the tool frame (rotated by -rz).
  const ToolVector& w = command.wrench;
  const Eigen::Vector2d planar = turned(w.head<2>(), -measured_rz);
  out->additional_wrench = {static_cast<float>(planar.x()),
                            static_cast<float>(planar.y()),
                            static_cast<float>(w[2]),
                            static_cast<float>(w[3]),
                            0,
                            0};
  out->krl.ints[fri::krl::kRemoteState] = static_cast<std::int32_t>(answer.handshake.state);
  out->krl.ints[fri::krl::kRemoteTrial] = answer.handshake.trial;
  out->krl.ints[fri::krl::kOutcome] = static_cast<std::int32_t>(answer.handshake.outcome);
}

}  // namespace seek::control
