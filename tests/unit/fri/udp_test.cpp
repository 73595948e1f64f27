#include "services/fri/udp.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <sys/socket.h>

namespace seek::fri {
namespace {

using std::chrono::microseconds;

TEST(FriUdp, MeasurementsAndCommandsCrossLoopback) {
  FriRemoteSocket remote("127.0.0.1", 0);
  FriControllerSocket controller("127.0.0.1", remote.port());
  Measurement m;
  m.header.send_sequence = 41;
  m.interface.state = State::kMonitor;
  ASSERT_TRUE(controller.send(m));
  Measurement received;
  ASSERT_TRUE(remote.receive(&received, microseconds(500000)));
  EXPECT_EQ(received.header.send_sequence, 41);
  Command c;
  c.header.reflected_sequence = 41;
  c.cartesian_pose[0] = 1;
  ASSERT_TRUE(remote.send(c));
  Command answer;
  ASSERT_TRUE(controller.receive(&answer, microseconds(500000)));
  EXPECT_EQ(answer.header.reflected_sequence, 41);
}

TEST(FriUdp, ReceiveKeepsTheNewestAndTimesOut) {
  FriRemoteSocket remote("127.0.0.1", 0);
  FriControllerSocket controller("127.0.0.1", remote.port());
  for (std::uint16_t i = 1; i <= 5; ++i) {
    Measurement m;
    m.header.send_sequence = i;
    controller.send(m);
  }
  Measurement received;
  ASSERT_TRUE(remote.receive(&received, microseconds(500000)));
  EXPECT_EQ(received.header.send_sequence, 5);
  EXPECT_FALSE(remote.receive(&received, microseconds(2000)));  // nothing more
}

TEST(FriUdp, DropsMalformedDatagrams) {
  FriRemoteSocket remote("127.0.0.1", 0);
  const int raw = socket(AF_INET, SOCK_DGRAM, 0);
  const sockaddr_in to = resolve("127.0.0.1", remote.port());
  const char junk[100] = {1, 2, 3};
  sendto(raw, junk, sizeof junk, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  Measurement m;
  EXPECT_FALSE(remote.receive(&m, microseconds(200000)));
  EXPECT_EQ(remote.dropped(), 1u);
  EXPECT_EQ(remote.last_error(), DecodeError::kWrongSize);
  close(raw);
}

TEST(FriUdp, SetupErrorsSayWhatToDo) {
  FriRemoteSocket first("127.0.0.1", 0);
  try {
    FriRemoteSocket second("127.0.0.1", first.port());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another process has it"), std::string::npos);
  }
  EXPECT_THROW(split_address("nowhere"), std::runtime_error);
  EXPECT_EQ(split_address("127.0.0.1:49938"),
            (std::pair<std::string, std::uint16_t>{"127.0.0.1", 49938}));
}

}  // namespace
}  // namespace seek::fri
