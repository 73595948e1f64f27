#include "services/base/channel.h"

#include <algorithm>

#include "services/base/error.h"

namespace seek {
namespace {

constexpr std::array<std::string_view, kChannelCount> kNames = {"x",  "y",  "z",  "rx", "ry", "rz",
                                                                "fx", "fy", "fz", "tx", "ty", "tz"};

std::string all_names(bool pose) {
  std::string out;
  for (Channel c : kAllChannels) {
    if (is_pose(c) != pose) continue;
    if (!out.empty()) out += ' ';
    out += channel_name(c);
  }
  return out;
}

}  // namespace

std::string_view channel_name(Channel channel) { return kNames[static_cast<size_t>(channel)]; }

std::string_view channel_unit(Channel channel) {
  if (is_rotation(channel)) return "rad";
  if (is_pose(channel)) return "m";
  switch (channel) {
    case Channel::kTx:
    case Channel::kTy:
    case Channel::kTz:
      return "Nm";
    default:
      return "N";
  }
}

std::optional<Channel> parse_channel(std::string_view name) {
  for (Channel c : kAllChannels) {
    if (channel_name(c) == name) return c;
  }
  return std::nullopt;
}

std::vector<Channel> parse_channel_names(const std::vector<std::string>& names, bool pose,
                                         std::string_view what) {
  std::vector<Channel> out;
  const std::string kind = pose ? "pose coordinate" : "wrench component";
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string where = std::string(what) + "[" + std::to_string(i) + "]";
    std::optional<Channel> c = parse_channel(names[i]);
    if (!c || is_pose(*c) != pose) {
      throw InputError(
          where, "'" + names[i] + "' is not a " + kind + "; expected one of " + all_names(pose));
    }
    if (std::find(out.begin(), out.end(), *c) != out.end()) {
      throw InputError(where, "'" + names[i] + "' is listed twice");
    }
    out.push_back(*c);
  }
  return out;
}

std::vector<Channel> parse_channel_list(std::string_view list, bool pose, std::string_view what) {
  std::vector<std::string> names;
  size_t start = 0;
  while (start <= list.size()) {
    size_t comma = list.find(',', start);
    if (comma == std::string_view::npos) comma = list.size();
    names.emplace_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  if (list.empty()) names.clear();
  return parse_channel_names(names, pose, what);
}

std::string join_channel_names(const std::vector<Channel>& channels, std::string_view sep) {
  std::string out;
  for (size_t i = 0; i < channels.size(); ++i) {
    if (i) out += sep;
    out += channel_name(channels[i]);
  }
  return out;
}

}  // namespace seek
