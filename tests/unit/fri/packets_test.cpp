#include "services/fri/packets.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace seek::fri {
namespace {

float float_at(const std::array<std::uint8_t, kMeasurementSize>& b, size_t offset) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<std::uint32_t>(b[offset + static_cast<size_t>(i)]) << (8 * i);
  return std::bit_cast<float>(v);
}
template <size_t N>
std::uint32_t u32_at(const std::array<std::uint8_t, N>& b, size_t offset) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<std::uint32_t>(b[offset + static_cast<size_t>(i)]) << (8 * i);
  return v;
}
template <size_t N>
std::uint16_t u16_at(const std::array<std::uint8_t, N>& b, size_t offset) {
  return static_cast<std::uint16_t>(b[offset] | (b[offset + 1] << 8));
}

// Every field a distinct value: field k of a block gets base + k.
Measurement distinct_measurement() {
  Measurement m;
  m.header = {0x1234, 0x5678, 0, 0};
  for (int i = 0; i < 16; ++i) {
    m.krl.reals[static_cast<size_t>(i)] = 100.0f + static_cast<float>(i);
    m.krl.ints[static_cast<size_t>(i)] = -1000 - i;
  }
  m.krl.bools = 0xA5C3;
  m.interface = {1.5f,  State::kCommand, Quality::kOk, 0.001f, 0.002f, 0.5f,
                 0.99f, 0.0001f,         0.00002f,     0.01f,  77};
  m.robot.power = 0x7F;
  m.robot.control = ControlStrategy::kCartesianImpedance;
  m.robot.error = 3;
  m.robot.warning = 4;
  auto fill = [](auto& array, float base) {
    for (size_t i = 0; i < array.size(); ++i) array[i] = base + static_cast<float>(i);
  };
  fill(m.robot.temperature, 30);
  fill(m.measured_joint_position, 200);
  fill(m.measured_cartesian_pose, 300);
  fill(m.commanded_joint_position, 400);
  fill(m.commanded_joint_offset, 500);
  fill(m.commanded_cartesian_pose, 600);
  fill(m.commanded_cartesian_offset, 700);
  fill(m.measured_joint_torque, 800);
  fill(m.estimated_external_joint_torque, 900);
  fill(m.estimated_external_wrench, 1000);
  fill(m.jacobian, 1100);
  fill(m.mass_matrix, 1200);
  fill(m.gravity, 1300);
  return m;
}

TEST(FriPackets, MeasurementFieldsSitAtTheirOffsets) {
  std::array<std::uint8_t, kMeasurementSize> b{};
  encode(distinct_measurement(), b);
  EXPECT_EQ(u16_at(b, 0), 0x1234);
  EXPECT_EQ(u16_at(b, 2), 0x5678);
  EXPECT_EQ(u16_at(b, 4), 916);
  EXPECT_EQ(u16_at(b, 6), 0x2006);
  EXPECT_EQ(float_at(b, 8), 100.0f);                            // realData[0]
  EXPECT_EQ(float_at(b, 68), 115.0f);                           // realData[15]
  EXPECT_EQ(static_cast<std::int32_t>(u32_at(b, 72)), -1000);   // intData[0]
  EXPECT_EQ(static_cast<std::int32_t>(u32_at(b, 132)), -1015);  // intData[15]
  EXPECT_EQ(u16_at(b, 136), 0xA5C3);
  EXPECT_EQ(u16_at(b, 138), 0);       // fill
  EXPECT_EQ(float_at(b, 140), 1.5f);  // timestamp
  EXPECT_EQ(u16_at(b, 144), 2);       // COMMAND
  EXPECT_EQ(u16_at(b, 146), 2);       // OK
  EXPECT_EQ(float_at(b, 148), 0.001f);
  EXPECT_EQ(float_at(b, 152), 0.002f);
  EXPECT_EQ(float_at(b, 156), 0.5f);
  EXPECT_EQ(float_at(b, 160), 0.99f);
  EXPECT_EQ(float_at(b, 164), 0.0001f);
  EXPECT_EQ(float_at(b, 168), 0.00002f);
  EXPECT_EQ(float_at(b, 172), 0.01f);
  EXPECT_EQ(u32_at(b, 176), 77u);
  EXPECT_EQ(u16_at(b, 180), 0x7F);
  EXPECT_EQ(u16_at(b, 182), 2);
  EXPECT_EQ(u16_at(b, 184), 3);
  EXPECT_EQ(u16_at(b, 186), 4);
  EXPECT_EQ(float_at(b, 188), 30.0f);
  EXPECT_EQ(float_at(b, 212), 36.0f);
  EXPECT_EQ(float_at(b, 216), 200.0f);   // msrJntPos
  EXPECT_EQ(float_at(b, 244), 300.0f);   // msrCartPos
  EXPECT_EQ(float_at(b, 256), 303.0f);   // msrCartPos[3]: x
  EXPECT_EQ(float_at(b, 292), 400.0f);   // cmdJntPos
  EXPECT_EQ(float_at(b, 320), 500.0f);   // cmdJntPosFriOffset
  EXPECT_EQ(float_at(b, 348), 600.0f);   // cmdCartPos
  EXPECT_EQ(float_at(b, 396), 700.0f);   // cmdCartPosFriOffset
  EXPECT_EQ(float_at(b, 444), 800.0f);   // msrJntTrq
  EXPECT_EQ(float_at(b, 472), 900.0f);   // estExtJntTrq
  EXPECT_EQ(float_at(b, 500), 1000.0f);  // estExtTcpFT
  EXPECT_EQ(float_at(b, 520), 1005.0f);
  EXPECT_EQ(float_at(b, 524), 1100.0f);  // jacobian
  EXPECT_EQ(float_at(b, 688), 1141.0f);
  EXPECT_EQ(float_at(b, 692), 1200.0f);  // massMatrix
  EXPECT_EQ(float_at(b, 884), 1248.0f);
  EXPECT_EQ(float_at(b, 888), 1300.0f);  // gravity
  EXPECT_EQ(float_at(b, 912), 1306.0f);
}

TEST(FriPackets, CommandFieldsSitAtTheirOffsets) {
  Command c;
  c.header = {7, 6, 0, 0};
  c.flags = flags::kCartesianImpedance;
  auto fill = [](auto& array, float base) {
    for (size_t i = 0; i < array.size(); ++i) array[i] = base + static_cast<float>(i);
  };
  fill(c.joint_position, 10);
  fill(c.cartesian_pose, 20);
  fill(c.additional_joint_torque, 40);
  fill(c.additional_wrench, 50);
  fill(c.joint_stiffness, 60);
  fill(c.joint_damping, 70);
  fill(c.cartesian_stiffness, 80);
  fill(c.cartesian_damping, 90);
  std::array<std::uint8_t, kCommandSize> b{};
  encode(c, b);
  auto f = [&](size_t offset) { return std::bit_cast<float>(u32_at(b, offset)); };
  EXPECT_EQ(u16_at(b, 4), 376);
  EXPECT_EQ(u16_at(b, 6), 0x1005);
  EXPECT_EQ(u32_at(b, 140), 0x3500u);
  EXPECT_EQ(f(144), 10.0f);
  EXPECT_EQ(f(172), 20.0f);
  EXPECT_EQ(f(216), 31.0f);
  EXPECT_EQ(f(220), 40.0f);
  EXPECT_EQ(f(248), 50.0f);
  EXPECT_EQ(f(272), 60.0f);
  EXPECT_EQ(f(300), 70.0f);
  EXPECT_EQ(f(328), 80.0f);
  EXPECT_EQ(f(352), 90.0f);
  EXPECT_EQ(f(372), 95.0f);
}

TEST(FriPackets, RoundTripsEveryField) {
  const Measurement m = distinct_measurement();
  std::array<std::uint8_t, kMeasurementSize> b{};
  encode(m, b);
  Measurement back;
  ASSERT_EQ(decode(b, &back), DecodeError::kNone);
  std::array<std::uint8_t, kMeasurementSize> again{};
  encode(back, again);
  EXPECT_EQ(b, again);
  EXPECT_EQ(back.interface.state, State::kCommand);
  EXPECT_EQ(back.krl.ints[15], -1015);
  EXPECT_EQ(back.gravity[6], 1306.0f);
}

TEST(FriPackets, RejectsWrongSizeIdPacketSizeAndNonFiniteValues) {
  std::array<std::uint8_t, kMeasurementSize> b{};
  encode(distinct_measurement(), b);
  Measurement m;
  EXPECT_EQ(decode(std::span<const std::uint8_t>(b.data(), 915), &m), DecodeError::kWrongSize);
  std::array<std::uint8_t, kMeasurementSize + 1> longer{};
  EXPECT_EQ(decode(longer, &m), DecodeError::kWrongSize);
  auto bad_id = b;
  bad_id[6] = 0x05;
  bad_id[7] = 0x10;
  EXPECT_EQ(decode(bad_id, &m), DecodeError::kWrongDatagramId);
  auto bad_size = b;
  bad_size[4] = 0x78;  // 376
  bad_size[5] = 0x01;
  EXPECT_EQ(decode(bad_size, &m), DecodeError::kWrongPacketSize);
  Measurement nan = distinct_measurement();
  nan.measured_cartesian_pose[3] = std::numeric_limits<float>::quiet_NaN();
  encode(nan, b);
  EXPECT_EQ(decode(b, &m), DecodeError::kNonFinite);
  Command c;
  c.cartesian_pose[0] = 1;
  c.additional_wrench[2] = std::numeric_limits<float>::infinity();
  std::array<std::uint8_t, kCommandSize> cb{};
  encode(c, cb);
  Command back;
  EXPECT_EQ(decode(cb, &back), DecodeError::kNonFinite);
  EXPECT_EQ(decode(b, &back), DecodeError::kWrongSize);  // a measurement is no command
  EXPECT_STREQ(decode_error_text(DecodeError::kWrongDatagramId), "wrong datagram id");
}

TEST(FriPackets, FramesAndWrenchesConvert) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.4, -0.1, 0.25);
  const Frame f = to_frame(pose);
  EXPECT_FLOAT_EQ(f[3], 0.4f);
  EXPECT_FLOAT_EQ(f[7], -0.1f);
  EXPECT_FLOAT_EQ(f[11], 0.25f);
  EXPECT_FLOAT_EQ(f[4], static_cast<float>(std::sin(0.3)));  // R10
  EXPECT_TRUE(to_isometry(f).isApprox(pose, 1e-6));
  Eigen::Matrix<double, 6, 1> ft;
  ft << 1, 2, 3, 4, 5, 6;  // Fx Fy Fz Tx Ty Tz
  const Wrench w = to_wrench(ft);
  EXPECT_EQ(w, (Wrench{1, 2, 3, 6, 5, 4}));  // FRI order [Fx Fy Fz Tz Ty Tx]
  EXPECT_EQ(to_force_torque(w), ft);
}

}  // namespace
}  // namespace seek::fri
