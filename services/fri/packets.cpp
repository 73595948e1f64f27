#include "services/fri/packets.h"

#include <bit>
#include <cmath>
#include <type_traits>
#include <utility>

namespace seek::fri {
namespace {

// Little-endian fields over a fixed buffer. Writer and Reader have the same interface, one
// `field()` per wire type, so the layouts below are walked by both: the field order of each
// packet is written once.
class Writer {
 public:
  explicit Writer(std::span<std::uint8_t> bytes) : bytes_(bytes) {}
  void field(std::uint16_t v) {
    bytes_[at_++] = static_cast<std::uint8_t>(v);
    bytes_[at_++] = static_cast<std::uint8_t>(v >> 8);
  }
  void field(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes_[at_++] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void field(std::int32_t v) { field(static_cast<std::uint32_t>(v)); }
  void field(float v) { field(std::bit_cast<std::uint32_t>(v)); }
  template <class Enum>
  requires std::is_enum_v<Enum>
  void field(Enum v) {  // every FRI enum is 16 bits on the wire
    field(static_cast<std::uint16_t>(v));
  }
  template <class T, size_t N>
  void field(const std::array<T, N>& values) {
    for (const T& v : values) field(v);
  }
  void fill16() { field(std::uint16_t{0}); }

 private:
  std::span<std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  void field(std::uint16_t& v) {
    v = static_cast<std::uint16_t>(bytes_[at_] | (bytes_[at_ + 1] << 8));
    at_ += 2;
  }
  void field(std::uint32_t& v) {
    v = 0;
    for (int i = 0; i < 4; ++i)
      v |= static_cast<std::uint32_t>(bytes_[at_ + static_cast<size_t>(i)]) << (8 * i);
    at_ += 4;
  }
  void field(std::int32_t& v) {
    std::uint32_t u = 0;
    field(u);
    v = static_cast<std::int32_t>(u);
  }
  void field(float& v) {
    std::uint32_t u = 0;
    field(u);
    v = std::bit_cast<float>(u);
  }
  template <class Enum>
  requires std::is_enum_v<Enum>
  void field(Enum& v) {  // sign-extended for the signed enums (kInvalid = -1)
    std::uint16_t u = 0;
    field(u);
    v = static_cast<Enum>(static_cast<std::underlying_type_t<Enum>>(u));
  }
  template <class T, size_t N>
  void field(std::array<T, N>& values) {
    for (T& v : values) field(v);
  }
  void fill16() {
    std::uint16_t ignored = 0;
    field(ignored);
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

// The FRI 1.x layouts, in wire order (services/fri/README.md). `P` is the packet, const for
// encoding; `Fields` is a Writer or a Reader.
template <class P, class Fields>
void header_fields(P& h, Fields& f) {
  f.field(h.send_sequence);
  f.field(h.reflected_sequence);
  f.field(h.packet_size);
  f.field(h.datagram_id);
}

// The size and id are the format's, whatever the caller's header says.
void write_envelope(Writer& w, const Header& header, std::size_t size, std::uint16_t id) {
  Header h = header;
  h.packet_size = static_cast<std::uint16_t>(size);
  h.datagram_id = id;
  header_fields(std::as_const(h), w);
}

template <class P, class Fields>
void krl_fields(P& k, Fields& f) {
  f.field(k.reals);
  f.field(k.ints);
  f.field(k.bools);
  f.fill16();
}

// Everything after the header.
template <class P, class Fields>
void measurement_fields(P& m, Fields& f) {
  krl_fields(m.krl, f);
  auto& s = m.interface;
  f.field(s.timestamp);
  f.field(s.state);
  f.field(s.quality);
  f.field(s.desired_measurement_period);
  f.field(s.desired_command_period);
  f.field(s.safety_limits);
  f.field(s.answer_rate);
  f.field(s.latency);
  f.field(s.jitter);
  f.field(s.miss_rate);
  f.field(s.miss_counter);
  f.field(m.robot.power);
  f.field(m.robot.control);
  f.field(m.robot.error);
  f.field(m.robot.warning);
  f.field(m.robot.temperature);
  f.field(m.measured_joint_position);
  f.field(m.measured_cartesian_pose);
  f.field(m.commanded_joint_position);
  f.field(m.commanded_joint_offset);
  f.field(m.commanded_cartesian_pose);
  f.field(m.commanded_cartesian_offset);
  f.field(m.measured_joint_torque);
  f.field(m.estimated_external_joint_torque);
  f.field(m.estimated_external_wrench);
  f.field(m.jacobian);
  f.field(m.mass_matrix);
  f.field(m.gravity);
}

template <class P, class Fields>
void command_fields(P& c, Fields& f) {
  krl_fields(c.krl, f);
  f.field(c.flags);
  f.field(c.joint_position);
  f.field(c.cartesian_pose);
  f.field(c.additional_joint_torque);
  f.field(c.additional_wrench);
  f.field(c.joint_stiffness);
  f.field(c.joint_damping);
  f.field(c.cartesian_stiffness);
  f.field(c.cartesian_damping);
}

template <size_t N>
bool finite(const std::array<float, N>& values) {
  for (float v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

DecodeError check_envelope(std::span<const std::uint8_t> bytes, std::size_t size,
                           std::uint16_t id) {
  if (bytes.size() != size) return DecodeError::kWrongSize;
  Reader r(bytes);
  Header h;
  header_fields(h, r);
  if (h.datagram_id != id) return DecodeError::kWrongDatagramId;
  if (h.packet_size != size) return DecodeError::kWrongPacketSize;
  return DecodeError::kNone;
}

}  // namespace

const char* decode_error_text(DecodeError error) {
  switch (error) {
    case DecodeError::kNone:
      return "ok";
    case DecodeError::kWrongSize:
      return "wrong datagram size";
    case DecodeError::kWrongDatagramId:
      return "wrong datagram id";
    case DecodeError::kWrongPacketSize:
      return "header packetSize disagrees with the datagram size";
    case DecodeError::kNonFinite:
      return "a value is NaN or infinite";
  }
  return "unknown";
}

void encode(const Measurement& m, std::span<std::uint8_t, kMeasurementSize> bytes) {
  Writer w(bytes);
  write_envelope(w, m.header, kMeasurementSize, kMeasurementDatagramId);
  measurement_fields(m, w);
}

void encode(const Command& c, std::span<std::uint8_t, kCommandSize> bytes) {
  Writer w(bytes);
  write_envelope(w, c.header, kCommandSize, kCommandDatagramId);
  command_fields(c, w);
}

DecodeError decode(std::span<const std::uint8_t> bytes, Measurement* m) {
  if (const DecodeError e = check_envelope(bytes, kMeasurementSize, kMeasurementDatagramId);
      e != DecodeError::kNone) {
    return e;
  }
  Reader r(bytes);
  header_fields(m->header, r);
  measurement_fields(*m, r);
  const InterfaceState& s = m->interface;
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
  if (const DecodeError e = check_envelope(bytes, kCommandSize, kCommandDatagramId);
      e != DecodeError::kNone) {
    return e;
  }
  Reader r(bytes);
  header_fields(c->header, r);
  command_fields(*c, r);
  // Every setpoint the controller could act on must be finite, whatever the flags say.
  if (!finite(c->krl.reals) || !finite(c->joint_position) || !finite(c->cartesian_pose) ||
      !finite(c->additional_joint_torque) || !finite(c->additional_wrench) ||
      !finite(c->joint_stiffness) || !finite(c->joint_damping) || !finite(c->cartesian_stiffness) ||
      !finite(c->cartesian_damping)) {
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
    for (int c = 0; c < 3; ++c)
      f[static_cast<size_t>(4 * r + c)] = static_cast<float>(pose.linear()(r, c));
    f[static_cast<size_t>(4 * r + 3)] = static_cast<float>(pose.translation()[r]);
  }
  return f;
}

Eigen::Vector4d tool_pose_of(const Frame& f) {
  return {f[3], f[7], f[11], std::atan2(static_cast<double>(f[4]), static_cast<double>(f[0]))};
}

Frame frame_of(const Eigen::Vector4d& pose) {
  const double c = std::cos(pose[3]), s = std::sin(pose[3]);
  return {static_cast<float>(c),
          static_cast<float>(-s),
          0,
          static_cast<float>(pose[0]),
          static_cast<float>(s),
          static_cast<float>(c),
          0,
          static_cast<float>(pose[1]),
          0,
          0,
          1,
          static_cast<float>(pose[2])};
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
