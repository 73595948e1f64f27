#include "services/fri/udp.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace seek::fri {

sockaddr_in resolve(const std::string& host, std::uint16_t port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  const std::string name = host == "localhost" ? "127.0.0.1" : host;
  if (inet_pton(AF_INET, name.c_str(), &address.sin_addr) != 1) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    if (getaddrinfo(name.c_str(), nullptr, &hints, &found) != 0 || !found) {
      throw std::runtime_error("cannot resolve host '" + host +
                               "'; give an IPv4 address such as 127.0.0.1");
    }
    address.sin_addr = reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr;
    freeaddrinfo(found);
  }
  return address;
}

std::pair<std::string, std::uint16_t> split_address(const std::string& address) {
  const size_t colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == address.size()) {
    throw std::runtime_error("'" + address + "' is not HOST:PORT");
  }
  const std::string port_text = address.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (*end != '\0' || port < 0 || port > 65535) {
    throw std::runtime_error("'" + address + "': the port must be a number from 0 to 65535");
  }
  return {address.substr(0, colon), static_cast<std::uint16_t>(port)};
}

UdpSocket::UdpSocket(const std::string& host, std::uint16_t port) {
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0)
    throw std::runtime_error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
  const sockaddr_in address = resolve(host, port);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int error = errno;
    close(fd_);
    fd_ = -1;
    throw std::runtime_error(
        "cannot bind UDP " + host + ":" + std::to_string(port) + ": " + std::strerror(error) +
        (error == EADDRINUSE ? " (another process has it; stop it or choose another port)" : ""));
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) close(fd_);
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

std::uint16_t UdpSocket::local_port() const {
  sockaddr_in address{};
  socklen_t length = sizeof address;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length);
  return ntohs(address.sin_port);
}

bool UdpSocket::enable_arrival_times() {
  const int on = 1;
  return setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) == 0;
}

long UdpSocket::receive_newest(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                               sockaddr_in* from, std::chrono::microseconds spin,
                               std::int64_t* arrived) {
  pollfd descriptor{fd_, POLLIN, 0};
  const auto spin_until = std::chrono::steady_clock::now() + std::min(spin, timeout);
  int ready = 0;
  while (spin.count() > 0 && (ready = poll(&descriptor, 1, 0)) == 0 &&
         std::chrono::steady_clock::now() < spin_until) {
  }
  if (ready == 0) {
    const auto left = timeout - std::min(spin, timeout);
    const timespec wait{static_cast<time_t>(left.count() / 1000000),
                        static_cast<long>((left.count() % 1000000) * 1000)};
    ready = ppoll(&descriptor, 1, &wait, nullptr);
  }
  if (ready <= 0) return ready == 0 ? 0 : -1;
  long newest = -1;
  alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec))> control{};
  for (;;) {
    iovec data{buffer.data(), buffer.size()};
    msghdr message{};
    message.msg_name = from;
    message.msg_namelen = sizeof(sockaddr_in);
    message.msg_iov = &data;
    message.msg_iovlen = 1;
    message.msg_control = control.data();
    message.msg_controllen = control.size();
    const ssize_t n = recvmsg(fd_, &message, MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) break;  // drained (EAGAIN) or an error after at least one datagram
    newest = static_cast<long>(n);
    if (arrived) {
      *arrived = 0;
      for (cmsghdr* c = CMSG_FIRSTHDR(&message); c; c = CMSG_NXTHDR(&message, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
          timespec t;
          std::memcpy(&t, CMSG_DATA(c), sizeof t);
          *arrived = static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
        }
      }
    }
  }
  return newest < 0 ? -1 : newest;
}

bool UdpSocket::send_to(std::span<const std::uint8_t> bytes, const sockaddr_in& to) {
  return sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to),
                sizeof to) == static_cast<ssize_t>(bytes.size());
}

FriRemoteSocket::FriRemoteSocket(const std::string& host, std::uint16_t port)
    : socket_(host, port) {}

bool FriRemoteSocket::receive(Measurement* out, std::chrono::microseconds timeout,
                              std::chrono::microseconds spin) {
  sockaddr_in from{};
  const long n = socket_.receive_newest(buffer_, timeout, &from, spin, &arrival_ns_);
  if (n <= 0) return false;
  const auto size = static_cast<std::size_t>(n);
  const DecodeError error = size > buffer_.size()
                                ? DecodeError::kWrongSize
                                : decode(std::span<const std::uint8_t>(buffer_.data(), size), out);
  if (error != DecodeError::kNone) {
    ++dropped_;
    last_error_ = error;
    return false;
  }
  controller_ = from;
  have_controller_ = true;
  return true;
}

bool FriRemoteSocket::send(const Command& command) {
  if (!have_controller_) return false;
  encode(command, out_);
  return socket_.send_to(out_, controller_);
}

FriControllerSocket::FriControllerSocket(const std::string& remote_host, std::uint16_t remote_port)
    : socket_("0.0.0.0", 0), remote_(resolve(remote_host, remote_port)) {}

bool FriControllerSocket::send(const Measurement& measurement) {
  encode(measurement, out_);
  return socket_.send_to(out_, remote_);
}

bool FriControllerSocket::send_datagram(std::span<const std::uint8_t> bytes) {
  return socket_.send_to(bytes, remote_);
}

long FriControllerSocket::receive_datagram(std::span<std::uint8_t> buffer,
                                           std::chrono::microseconds timeout,
                                           std::chrono::microseconds spin, std::int64_t* arrived) {
  sockaddr_in from{};
  const long n = socket_.receive_newest(buffer, timeout, &from, spin, arrived);
  return n < 0 ? 0 : n;
}

bool FriControllerSocket::decode(std::span<const std::uint8_t> bytes, Command* out) {
  if (fri::decode(bytes, out) != DecodeError::kNone) {
    ++dropped_;
    return false;
  }
  return true;
}

bool FriControllerSocket::receive(Command* out, std::chrono::microseconds timeout,
                                  std::chrono::microseconds spin) {
  const long n = receive_datagram(buffer_, timeout, spin);
  if (n <= 0) return false;
  const auto size = static_cast<std::size_t>(n);
  if (size > buffer_.size()) {
    ++dropped_;
    return false;
  }
  return decode(std::span<const std::uint8_t>(buffer_.data(), size), out);
}

}  // namespace seek::fri
