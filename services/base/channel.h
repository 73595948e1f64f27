#pragma once
// The named task-space channels of a demonstration, skill or plan.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace seek {

// Pose coordinates x y z (m) and rx ry rz (rad), wrench components fx fy fz (N), tx ty tz (Nm).
enum class Channel { kX, kY, kZ, kRx, kRy, kRz, kFx, kFy, kFz, kTx, kTy, kTz };

inline constexpr int kChannelCount = 12;
inline constexpr std::array<Channel, kChannelCount> kAllChannels = {
    Channel::kX,  Channel::kY,  Channel::kZ,  Channel::kRx, Channel::kRy, Channel::kRz,
    Channel::kFx, Channel::kFy, Channel::kFz, Channel::kTx, Channel::kTy, Channel::kTz};

std::string_view channel_name(Channel channel);
std::string_view channel_unit(Channel channel);  // "m", "rad", "N" or "Nm"
std::optional<Channel> parse_channel(std::string_view name);

inline bool is_pose(Channel c) { return static_cast<int>(c) <= static_cast<int>(Channel::kRz); }
inline bool is_wrench(Channel c) { return !is_pose(c); }
inline bool is_rotation(Channel c) {
  return c == Channel::kRx || c == Channel::kRy || c == Channel::kRz;
}

// "x,y,rz" -> {kX, kY, kRz}. Throws InputError naming `what` (e.g. "--motion") on an unknown
// name, a duplicate, or a channel of the wrong kind (`pose` true: only x..rz allowed).
std::vector<Channel> parse_channel_list(std::string_view list, bool pose, std::string_view what);
std::vector<Channel> parse_channel_names(const std::vector<std::string>& names, bool pose,
                                         std::string_view what);
std::string join_channel_names(const std::vector<Channel>& channels, std::string_view sep = ",");

}  // namespace seek
