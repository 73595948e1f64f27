#pragma once
// The joints seek-sim reports. The cell is a Cartesian robot; a KRC reports the joints of an
// LWR4+, and seek-agent walks its plans through them (kinematics/path_check.h). So the cell's
// tool is held by an LWR4+ mounted `origin` below and behind the cell's origin, the tool upright
// with the flange `tool_length` above its centre, and its joints follow the tool by the
// minimum-norm motion (damped least squares from the last period's joints). The Cartesian
// poses stay in the cell's frame, as a KRC reports them in the BASE frame it was given ($BASE,
// here the cell's) rather than the arm's foot.
//
// The mounting is seek's choice, not the paper's (it gives no layout): the part 0.54 m in front
// of the base and 0.26 m above its foot puts the arm at q = (0, -30, 0, 90, 0, -60, 0) deg with
// the tool at the part, an elbow-up posture well away from its ranges and singularities. The
// tool length is the wrist sensor (ATI Mini45, 15.7 mm), its adapter and the peg.
// Real-time safe: no allocation.

#include <Eigen/Core>

#include "services/kinematics/lwr4.h"

namespace seek::sim {

struct ArmMount {
  Eigen::Vector3d origin{0.54, 0, 0.26};  // the cell's origin in the arm's base frame, m
  double tool_length = 0.12;              // m from the tool's centre up to the flange
};

class ReportedArm {
 public:
  explicit ReportedArm(ArmMount mount = {});
  // The joints holding the tool at `pose` (x, y, z, rz, the cell's frame).
  const kinematics::Joints& follow(const Eigen::Vector4d& pose);
  const kinematics::Joints& joints() const { return q_; }

 private:
  ArmMount mount_;
  Eigen::Matrix3d upright_;  // the flange's orientation at rz = 0
  kinematics::Joints q_;
  bool settled_ = false;  // the first pose gets as many steps as it needs
};

}  // namespace seek::sim
