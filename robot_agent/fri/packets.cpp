#include "robot_agent/fri/packets.h"

#include <bit>
#include <cmath>

namespace seek::fri {
namespace {

// Little-endian field writer over a fixed buffer; positions follow the FRI 1.x layout.
class Writer {
 public:
  explicit Writer(std::span<std::uint8_t> bytes) : bytes_(bytes) {}
  void u16(std::uint16_t v) {
    bytes_[at_++] = static_cast<std::uint8_t>(v);
    bytes_[at_++] = static_cast<std::uint8_t>(v >> 8);
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes_[at_++] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  template <size_t N>
  void f32(const std::array<float, N>& values) {
    for (float v : values) f32(v);
  }
  std::size_t at() const { return at_; }

 private:
  std::span<std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  std::uint16_t u16() {
    const auto v = static_cast<std::uint16_t>(bytes_[at_] | (bytes_[at_ + 1] << 8));
    at_ += 2;
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(bytes_[at_ + static_cast<size_t>(i)]) << (8 * i);
    at_ += 4;
    return v;
  }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  float f32() { return std::bit_cast<float>(u32()); }
  template <size_t N>
  void f32(std::array<float, N>& values) {
    for (float& v : values) v = f32();
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

void write_header(Writer& w, const Header& h, std::uint16_t size, std::uint16_t id) {
  w.u16(h.send_sequence);
  w.u16(h.reflected_sequence);
  w.u16(size);
  w.u16(id);
}

void read_header(Reader& r, Header& h) {
  h.send_sequence = r.u16();
  h.reflected_sequence = r.u16();
  h.packet_size = r.u16();
  h.datagram_id = r.u16();
}

void write_krl(Writer& w, const KrlData& k) {
  w.f32(k.reals);
  for (std::int32_t v : k.ints) w.i32(v);
  w.u16(k.bools);
  w.u16(0);  // fill
}

void read_krl(Reader& r, KrlData& k) {
  r.f32(k.reals);
  for (std::int32_t& v : k.ints) v = r.i32();
  k.bools = r.u16();
  r.u16();
}

template <size_t N>
bool finite(const std::array<float, N>& values) {
  for (float v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

DecodeError check_envelope(std::span<const std::uint8_t> bytes, std::size_t size, std::uint16_t id) {
  if (bytes.size() != size) return DecodeError::kWrongSize;
  Reader r(bytes);
  Header h;
  read_header(r, h);
  if (h.datagram_id != id) return DecodeError::kWrongDatagramId;
  if (h.packet_size != size) return DecodeError::kWrongPacketSize;
  return DecodeError::kNone;
}

}  // namespace

const char* decode_error_text(DecodeError error) {
  switch (error) {
    case DecodeError::kNone: return "ok";
    case DecodeError::kWrongSize: return "wrong datagram size";
    case DecodeError::kWrongDatagramId: return "wrong datagram id";
    case DecodeError::kWrongPacketSize: return "header packetSize disagrees with the datagram size";
    case DecodeError::kNonFinite: return "a value is NaN or infinite";
  }
  return "unknown";
}

void encode(const Measurement& m, std::span<std::uint8_t, kMeasurementSize> bytes) {
  Writer w(bytes);
  write_header(w, m.header, kMeasurementSize, kMeasurementDatagramId);
  write_krl(w, m.krl);
  const InterfaceState& s = m.interface;
  w.f32(s.timestamp);
  w.u16(static_cast<std::uint16_t>(s.state));
  w.u16(static_cast<std::uint16_t>(s.quality));
  w.f32(s.desired_measurement_period);
  w.f32(s.desired_command_period);
  w.f32(s.safety_limits);
  w.f32(s.answer_rate);
  w.f32(s.latency);
  w.f32(s.jitter);
  w.f32(s.miss_rate);
  w.u32(s.miss_counter);
  w.u16(m.robot.power);
  w.u16(static_cast<std::uint16_t>(m.robot.control));
  w.u16(m.robot.error);
  w.u16(m.robot.warning);
  w.f32(m.robot.temperature);
  w.f32(m.measured_joint_position);
  w.f32(m.measured_cartesian_pose);
  w.f32(m.commanded_joint_position);
  w.f32(m.commanded_joint_offset);
  w.f32(m.commanded_cartesian_pose);
  w.f32(m.commanded_cartesian_offset);
  w.f32(m.measured_joint_torque);
  w.f32(m.estimated_external_joint_torque);
  w.f32(m.estimated_external_wrench);
  w.f32(m.jacobian);
  w.f32(m.mass_matrix);
  w.f32(m.gravity);
}

void encode(const Command& c, std::span<std::uint8_t, kCommandSize> bytes) {
  Writer w(bytes);
  write_header(w, c.header, kCommandSize, kCommandDatagramId);
  write_krl(w, c.krl);
  w.u32(c.flags);
  w.f32(c.joint_position);
  w.f32(c.cartesian_pose);
  w.f32(c.additional_joint_torque);
  w.f32(c.additional_wrench);
  w.f32(c.joint_stiffness);
  w.f32(c.joint_damping);
  w.f32(c.cartesian_stiffness);
  w.f32(c.cartesian_damping);
}

DecodeError decode(std::span<const std::uint8_t> bytes, Measurement* m) {
  if (const DecodeError e = check_envelope(bytes, kMeasurementSize, kMeasurementDatagramId); e != DecodeError::kNone) {
    return e;
  }
  Reader r(bytes);
  read_header(r, m->header);
  read_krl(r, m->krl);
  InterfaceState& s = m->interface;
  s.timestamp = r.f32();
  s.state = static_cast<State>(static_cast<std::int16_t>(r.u16()));
  s.quality = static_cast<Quality>(static_cast<std::int16_t>(r.u16()));
  s.desired_measurement_period = r.f32();
  s.desired_command_period = r.f32();
  s.safety_limits = r.f32();
  s.answer_rate = r.f32();
  s.latency = r.f32();
  s.jitter = r.f32();
  s.miss_rate = r.f32();
  s.miss_counter = r.u32();
  m->robot.power = r.u16();
  m->robot.control = static_cast<ControlStrategy>(r.u16());
  m->robot.error = r.u16();
  m->robot.warning = r.u16();
  r.f32(m->robot.temperature);
  r.f32(m->measured_joint_position);
  r.f32(m->measured_cartesian_pose);
  r.f32(m->commanded_joint_position);
  r.f32(m->commanded_joint_offset);
  r.f32(m->commanded_cartesian_pose);
  r.f32(m->commanded_cartesian_offset);
  r.f32(m->measured_joint_torque);
  r.f32(m->estimated_external_joint_torque);
  r.f32(m->estimated_external_wrench);
  r.f32(m->jacobian);
  r.f32(m->mass_matrix);
  r.f32(m->gravity);
  // What a remote acts on must be finite.
  if (!std::isfinite(s.timestamp) || !finite(m->krl.reals) || !finite(m->measured_cartesian_pose) ||
      !finite(m->commanded_cartesian_pose) || !finite(m->commanded_cartesian_offset) ||
      !finite(m->measured_joint_position) || !finite(m->commanded_joint_position) ||
      !finite(m->estimated_external_wrench)) {
    return DecodeError::kNonFinite;
  }
  return DecodeError::kNone;
}

DecodeError decode(std::span<const std::uint8_t> bytes, Command* c) {
  if (const DecodeError e = check_envelope(bytes, kCommandSize, kCommandDatagramId); e != DecodeError::kNone) {
    return e;
  }
  Reader r(bytes);
  read_header(r, c->header);
  read_krl(r, c->krl);
  c->flags = r.u32();
  r.f32(c->joint_position);
  r.f32(c->cartesian_pose);
  r.f32(c->additional_joint_torque);
  r.f32(c->additional_wrench);
  r.f32(c->joint_stiffness);
  r.f32(c->joint_damping);
  r.f32(c->cartesian_stiffness);
  r.f32(c->cartesian_damping);
  // Every setpoint the controller could act on must be finite, whatever the flags say.
  if (!finite(c->krl.reals) || !finite(c->joint_position) || !finite(c->cartesian_pose) ||
      !finite(c->additional_joint_torque) || !finite(c->additional_wrench) || !finite(c->joint_stiffness) ||
      !finite(c->joint_damping) || !finite(c->cartesian_stiffness) || !finite(c->cartesian_damping)) {
    return DecodeError::kNonFinite;
  }
  return DecodeError::kNone;
}

Eigen::Isometry3d to_isometry(const Frame& f) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = f[static_cast<size_t>(4 * r + c)];
    pose.translation()[r] = f[static_cast<size_t>(4 * r + 3)];
  }
  return pose;
}

Frame to_frame(const Eigen::Isometry3d& pose) {
  Frame f{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f[static_cast<size_t>(4 * r + c)] = static_cast<float>(pose.linear()(r, c));
    f[static_cast<size_t>(4 * r + 3)] = static_cast<float>(pose.translation()[r]);
  }
  return f;
}

Eigen::Vector4d tool_pose_of(const Frame& f) {
  return {f[3], f[7], f[11], std::atan2(static_cast<double>(f[4]), static_cast<double>(f[0]))};
}

Frame frame_of(const Eigen::Vector4d& pose) {
  const double c = std::cos(pose[3]), s = std::sin(pose[3]);
  return {static_cast<float>(c), static_cast<float>(-s), 0, static_cast<float>(pose[0]),
          static_cast<float>(s), static_cast<float>(c),  0, static_cast<float>(pose[1]),
          0,                     0,                      1, static_cast<float>(pose[2])};
}

Eigen::Matrix<double, 6, 1> to_force_torque(const Wrench& w) {
  Eigen::Matrix<double, 6, 1> out;
  out << w[0], w[1], w[2], w[5], w[4], w[3];
  return out;
}

Wrench to_wrench(const Eigen::Matrix<double, 6, 1>& ft) {
  return {static_cast<float>(ft[0]), static_cast<float>(ft[1]), static_cast<float>(ft[2]),
          static_cast<float>(ft[5]), static_cast<float>(ft[4]), static_cast<float>(ft[3])};
}

}  // namespace seek::fri
