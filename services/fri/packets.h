#pragma once
// KUKA FRI 1.x (LWR4+ on KRC2 lr) datagrams: the 916-byte measurement the controller sends
// every sample period and the 376-byte command the remote answers with. Little-endian, IEEE-754
// float32 reals, natural alignment (the packed layout is the same bytes). Frames are 3x4
// row-major homogeneous matrices; wrenches are [Fx Fy Fz Tz Ty Tx] in the task frame.
//
// Sign of estExtTcpFT and addTcpFT in seek (the KUKA documentation leaves it open):
// estExtTcpFT is the wrench the environment exerts on the tool (pressing down on a surface
// reads +Fz: the surface pushes up), the same convention as a demonstration's F/T columns;
// addTcpFT is the wrench the controller adds, acting on the tool (negative Fz presses down).
//
// Encoding and decoding are real-time safe: no allocation, no exceptions, fixed-size buffers.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace seek::fri {

inline constexpr std::size_t kMeasurementSize = 916;
inline constexpr std::size_t kCommandSize = 376;
inline constexpr std::uint16_t kMeasurementDatagramId = 0x2006;
inline constexpr std::uint16_t kCommandDatagramId = 0x1005;
inline constexpr std::uint16_t kDefaultRemotePort = 49938;
inline constexpr int kJoints = 7;

// The Cartesian impedance the KRC accepts; outside it, it drops to monitor mode
// (reference/FRI.md, "safety"). seek-sim enforces it, seek-agent clamps to it.
struct ImpedanceRanges {
  double min_stiffness = 0.01, max_stiffness = 5000;       // N/m
  double min_stiffness_rz = 0.01, max_stiffness_rz = 300;  // Nm/rad
  double min_damping = 0.1, max_damping = 1.0;             // normalised
};

enum class State : std::int16_t { kInvalid = -1, kOff = 0, kMonitor = 1, kCommand = 2 };
enum class Quality : std::int16_t {
  kInvalid = -1,
  kUnacceptable = 0,
  kBad = 1,
  kOk = 2,
  kPerfect = 3
};
enum class ControlStrategy : std::uint16_t {
  kOther = 0,
  kJointPosition = 1,
  kCartesianImpedance = 2,
  kJointImpedance = 3
};

// cmdFlags bits.
namespace flags {
inline constexpr std::uint32_t kJointPosition = 0x0001;
inline constexpr std::uint32_t kJointTorque = 0x0004;
inline constexpr std::uint32_t kJointStiffness = 0x0010;
inline constexpr std::uint32_t kJointDamping = 0x0020;
inline constexpr std::uint32_t kCartesianPosition = 0x0100;
inline constexpr std::uint32_t kTcpWrench = 0x0400;
inline constexpr std::uint32_t kCartesianStiffness = 0x1000;
inline constexpr std::uint32_t kCartesianDamping = 0x2000;
// Cartesian impedance with a superposed wrench (paper eqs. 9-10).
inline constexpr std::uint32_t kCartesianImpedance =
    kCartesianPosition | kTcpWrench | kCartesianStiffness | kCartesianDamping;
}  // namespace flags

struct Header {
  std::uint16_t send_sequence = 0;       // own counter, +1 per packet (wraps)
  std::uint16_t reflected_sequence = 0;  // the send_sequence of the packet this answers
  std::uint16_t packet_size = 0;
  std::uint16_t datagram_id = 0;
};

// $FRI_TO_* in a measurement, $FRI_FRM_* in a command: the robot program's own data.
struct KrlData {
  std::array<float, 16> reals{};
  std::array<std::int32_t, 16> ints{};
  std::uint16_t bools = 0;  // bit i = boolean i
};

struct InterfaceState {
  float timestamp = 0;  // s
  State state = State::kOff;
  Quality quality = Quality::kInvalid;
  float desired_measurement_period = 0;  // s
  float desired_command_period = 0;      // s
  float safety_limits = 0;
  // Over the last 100 packets:
  float answer_rate = 0;  // answered / sent
  float latency = 0;      // s
  float jitter = 0;       // s
  float miss_rate = 0;
  std::uint32_t miss_counter = 0;  // since start
};

struct RobotState {
  std::uint16_t power = 0;  // per-drive bits; non-zero = drives on
  ControlStrategy control = ControlStrategy::kOther;
  std::uint16_t error = 0;
  std::uint16_t warning = 0;
  std::array<float, kJoints> temperature{};
};

using Frame = std::array<float, 12>;  // 3x4 row-major, metres
using Wrench = std::array<float, 6>;  // [Fx Fy Fz Tz Ty Tx]
using Joints = std::array<float, kJoints>;

struct Measurement {
  Header header;
  KrlData krl;
  InterfaceState interface;
  RobotState robot;
  Joints measured_joint_position{};
  Frame measured_cartesian_pose{};
  Joints commanded_joint_position{};
  Joints commanded_joint_offset{};
  Frame commanded_cartesian_pose{};
  Frame commanded_cartesian_offset{};
  Joints measured_joint_torque{};
  Joints estimated_external_joint_torque{};
  Wrench estimated_external_wrench{};
  std::array<float, 42> jacobian{};     // 6x7 row-major, rows [X Y Z RZ RY RX]
  std::array<float, 49> mass_matrix{};  // 7x7
  Joints gravity{};
};

struct Command {
  Header header;
  KrlData krl;
  std::uint32_t flags = 0;
  Joints joint_position{};
  Frame cartesian_pose{};
  Joints additional_joint_torque{};
  Wrench additional_wrench{};  // addTcpFT
  Joints joint_stiffness{};
  Joints joint_damping{};
  std::array<float, 6> cartesian_stiffness{};  // [Cx Cy Cz] N/m, [Ca(Rz) Cb(Ry) Cc(Rx)] Nm/rad
  std::array<float, 6> cartesian_damping{};    // normalised (damping ratios)
};

enum class DecodeError {
  kNone,
  kWrongSize,        // not exactly 916 (376) bytes
  kWrongDatagramId,  // not 0x2006 (0x1005)
  kWrongPacketSize,  // the header's packetSize disagrees with the datagram
  kNonFinite,        // a real the peer acts on is NaN or infinite
};
const char* decode_error_text(DecodeError error);

void encode(const Measurement& measurement, std::span<std::uint8_t, kMeasurementSize> bytes);
void encode(const Command& command, std::span<std::uint8_t, kCommandSize> bytes);
// Never reads outside `bytes`; on an error `out` is left in an unspecified state.
DecodeError decode(std::span<const std::uint8_t> bytes, Measurement* out);
DecodeError decode(std::span<const std::uint8_t> bytes, Command* out);

// Frames between FRI's 3x4 row-major layout and Eigen.
Eigen::Isometry3d to_isometry(const Frame& frame);
Frame to_frame(const Eigen::Isometry3d& pose);

// The pose (x, y, z, rz) of a tool whose rotations about x and y are held fixed, and back.
Eigen::Vector4d tool_pose_of(const Frame& frame);
Frame frame_of(const Eigen::Vector4d& pose);

// [Fx Fy Fz Tx Ty Tz] (Eigen's natural order) <-> FRI's [Fx Fy Fz Tz Ty Tx].
Eigen::Matrix<double, 6, 1> to_force_torque(const Wrench& wrench);
Wrench to_wrench(const Eigen::Matrix<double, 6, 1>& force_torque);

}  // namespace seek::fri
