#include "services/rpc/replicas.h"

#include <algorithm>
#include <charconv>

#include "services/base/error.h"

namespace seek::rpc {
namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// A gRPC target URI names its scheme: dns:///name:port, ipv4:a:p,b:p, unix:/path.
bool is_target_uri(const std::string& replica) {
  for (const char* scheme : {"dns:", "ipv4:", "ipv6:", "unix:", "unix-abstract:"}) {
    if (replica.rfind(scheme, 0) == 0) return true;
  }
  return false;
}

}  // namespace

std::vector<std::string> split_replicas(const std::string& addresses, const std::string& field) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = addresses.find(',', begin);
    const std::string replica = trimmed(addresses.substr(begin, end - begin));
    const std::string where = field + " (replica " + std::to_string(out.size() + 1) + ")";
    if (replica.empty()) {
      throw InputError(where,
                       "is empty; expected HOST:PORT[,HOST:PORT...] or a gRPC target such "
                       "as dns:///planner:50051");
    }
    if (!is_target_uri(replica)) {
      const std::size_t colon = replica.rfind(':');
      const std::string port = colon == std::string::npos ? "" : replica.substr(colon + 1);
      int value = 0;
      const auto [rest, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
      if (colon == std::string::npos || colon == 0 || port.empty() || ec != std::errc() ||
          rest != port.data() + port.size() || value < 1 || value > 65535) {
        throw InputError(where, "'" + replica + "' is not HOST:PORT with a port in 1-65535");
      }
    }
    if (std::find(out.begin(), out.end(), replica) != out.end())
      throw InputError(where, "'" + replica + "' is named twice; name each replica once");
    out.push_back(replica);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return out;
}

bool worth_another_replica(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
    case grpc::StatusCode::CANCELLED:
    case grpc::StatusCode::ABORTED:
    case grpc::StatusCode::INTERNAL:
    case grpc::StatusCode::UNKNOWN:
      return true;
    default:
      return false;
  }
}

namespace {

constexpr std::chrono::seconds kFirstRest{1};
constexpr std::chrono::seconds kLongestRest{30};

}  // namespace

std::size_t Replicas::next() {
  std::lock_guard lock(mutex_);
  const Clock::time_point now = Clock::now();
  const std::size_t first = next_;
  for (std::size_t k = 0; k < size(); ++k) {
    const std::size_t i = (first + k) % size();
    if (now >= rest_until_[i] && channels_[i]->GetState(false) != GRPC_CHANNEL_TRANSIENT_FAILURE) {
      next_ = i + 1;
      return i;
    }
  }
  next_ = first + 1;
  return first % size();
}

void Replicas::failed(std::size_t i) {
  std::lock_guard lock(mutex_);
  rest_[i] = rest_[i] == Clock::duration::zero()
                 ? std::chrono::duration_cast<Clock::duration>(kFirstRest)
                 : std::min<Clock::duration>(2 * rest_[i], kLongestRest);
  rest_until_[i] = Clock::now() + rest_[i];
}

void Replicas::succeeded(std::size_t i) {
  std::lock_guard lock(mutex_);
  rest_[i] = Clock::duration::zero();
  rest_until_[i] = Clock::time_point{};
}

bool Replicas::resting(std::size_t i) const {
  std::lock_guard lock(mutex_);
  return Clock::now() < rest_until_.at(i);
}

Replicas::Replicas(const std::string& addresses, const ClientTls& tls, const std::string& field)
    : addresses_(split_replicas(addresses, field)) {
  for (const std::string& address : addresses_)
    channels_.push_back(open_client_channel(address, tls));
  rest_until_.assign(size(), Clock::time_point{});
  rest_.assign(size(), Clock::duration::zero());
}

}  // namespace seek::rpc
