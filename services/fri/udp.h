#pragma once
// UDP for FRI: one socket per role, set up before the first packet; receiving and sending are
// real-time safe (no allocation, bounded waits, no exceptions).
//
//  - FriRemoteSocket: the remote's side (seek-agent). Binds the FRI port, learns the
//    controller's address from each measurement, answers there.
//  - FriControllerSocket: the controller's side (seek-sim). Sends measurements to the remote's
//    address, receives its commands.
// Both drop any datagram of the wrong size or id, and on receive keep the newest datagram
// waiting (older ones are stale by definition).

#include <netinet/in.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "services/fri/packets.h"

namespace seek::fri {

// Throws std::runtime_error (setup only): what went wrong and how to fix it.
class UdpSocket {
 public:
  UdpSocket() = default;
  UdpSocket(const std::string& host, std::uint16_t port);  // bound; port 0 = any
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  std::uint16_t local_port() const;
  // Waits up to `timeout` for a datagram, then drains the socket keeping the newest one.
  // Polls without sleeping for the first `spin` of the wait: a reply due within microseconds
  // is then not delayed by a wake-up. Returns its size, 0 on timeout, -1 on an error.
  // With arrival times on, `arrived` (if given) gets the kernel's receive time of the datagram
  // returned (CLOCK_REALTIME, ns), else 0.
  long receive_newest(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                      sockaddr_in* from,
                      std::chrono::microseconds spin = std::chrono::microseconds(0),
                      std::int64_t* arrived = nullptr);
  // SO_TIMESTAMPNS: the kernel stamps each datagram as it arrives (setup; false if refused).
  bool enable_arrival_times();
  bool send_to(std::span<const std::uint8_t> bytes, const sockaddr_in& to);
  int descriptor() const { return fd_; }

 private:
  int fd_ = -1;
};

// host:port -> sockaddr_in (IPv4; "localhost" is 127.0.0.1). Throws std::runtime_error.
sockaddr_in resolve(const std::string& host, std::uint16_t port);
// "host:port" split; throws std::runtime_error naming the text.
std::pair<std::string, std::uint16_t> split_address(const std::string& address);

class FriRemoteSocket {
 public:
  explicit FriRemoteSocket(const std::string& host = "127.0.0.1",
                           std::uint16_t port = kDefaultRemotePort);

  // The newest valid measurement within `timeout`: true and `out` filled, or false (timeout).
  // Malformed datagrams are counted and dropped.
  bool receive(Measurement* out, std::chrono::microseconds timeout,
               std::chrono::microseconds spin = std::chrono::microseconds(0));
  // The answer to the last measurement's sender.
  bool send(const Command& command);
  std::uint16_t port() const { return socket_.local_port(); }
  std::uint64_t dropped() const { return dropped_; }
  DecodeError last_error() const { return last_error_; }
  // Kernel arrival times of measurements (for tracing where a period's time goes).
  bool enable_arrival_times() { return socket_.enable_arrival_times(); }
  std::int64_t last_arrival_ns() const { return arrival_ns_; }  // CLOCK_REALTIME; 0 if off

 private:
  UdpSocket socket_;
  std::int64_t arrival_ns_ = 0;
  sockaddr_in controller_{};
  bool have_controller_ = false;
  std::array<std::uint8_t, 2048> buffer_{};
  std::array<std::uint8_t, kCommandSize> out_{};
  std::uint64_t dropped_ = 0;
  DecodeError last_error_ = DecodeError::kNone;
};

class FriControllerSocket {
 public:
  FriControllerSocket(const std::string& remote_host, std::uint16_t remote_port);

  bool send(const Measurement& measurement);
  bool receive(Command* out, std::chrono::microseconds timeout,
               std::chrono::microseconds spin = std::chrono::microseconds(0));
  // Raw datagrams, for a shell that injects faults between the codec and the wire: send as
  // given; receive the newest datagram (its size; 0 on timeout); decode (false and counted as
  // dropped if malformed).
  bool send_datagram(std::span<const std::uint8_t> bytes);
  long receive_datagram(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                        std::chrono::microseconds spin = std::chrono::microseconds(0),
                        std::int64_t* arrived = nullptr);
  bool enable_arrival_times() { return socket_.enable_arrival_times(); }
  bool decode(std::span<const std::uint8_t> bytes, Command* out);
  std::uint64_t dropped() const { return dropped_; }

 private:
  UdpSocket socket_;
  sockaddr_in remote_{};
  std::array<std::uint8_t, 2048> buffer_{};
  std::array<std::uint8_t, kMeasurementSize> out_{};
  std::uint64_t dropped_ = 0;
};

}  // namespace seek::fri
