#include "services/demonstration/demonstration.h"

#include <cmath>

#include "services/base/error.h"
#include "services/base/number_format.h"

namespace seek {
std::optional<Eigen::Index> Demonstration::column(Channel channel) const {
  for (size_t i = 0; i < channels.size(); ++i) {
    if (channels[i] == channel) return static_cast<Eigen::Index>(i);
  }
  return std::nullopt;
}

void validate_demonstration(const Demonstration& demo, const std::string& whole,
                            const SampleLocator& locate) {
  bool any_pose = false;
  for (size_t i = 0; i < demo.channels.size(); ++i) {
    any_pose = any_pose || is_pose(demo.channels[i]);
    for (size_t j = 0; j < i; ++j) {
      if (demo.channels[i] == demo.channels[j]) {
        throw InputError(
            demo.channels_origin.empty() ? whole : demo.channels_origin,
            "channel '" + std::string(channel_name(demo.channels[i])) + "' appears twice");
      }
    }
  }
  if (!any_pose) {
    throw InputError(demo.channels_origin.empty() ? whole : demo.channels_origin,
                     "no pose channel; expected at least one of x y z rx ry rz");
  }
  if (demo.values.rows() != demo.t.size() ||
      demo.values.cols() != static_cast<Eigen::Index>(demo.channels.size())) {
    throw InputError(whole, "expected one value per channel and sample");
  }
  if (demo.samples() < kMinDemonstrationSamples) {
    throw InputError(whole, "has " + std::to_string(demo.samples()) +
                                " samples; a demonstration needs at least " +
                                std::to_string(kMinDemonstrationSamples));
  }
  for (Eigen::Index i = 0; i < demo.samples(); ++i) {
    if (!std::isfinite(demo.t[i])) {
      throw InputError(locate(i, -1), "must be a finite number");
    }
    if (i > 0 && !(demo.t[i] > demo.t[i - 1])) {
      throw InputError(locate(i, -1), demo.t[i] == demo.t[i - 1]
                                          ? "duplicate timestamp " + format_double(demo.t[i])
                                          : "must be greater than the previous timestamp (" +
                                                format_double(demo.t[i]) + " after " +
                                                format_double(demo.t[i - 1]) + ")");
    }
    for (Eigen::Index c = 0; c < demo.values.cols(); ++c) {
      if (!std::isfinite(demo.values(i, c))) {
        throw InputError(locate(i, static_cast<int>(c)), "must be a finite number");
      }
    }
  }
}

void require_channels(const Demonstration& demo, const std::vector<Channel>& channels,
                      const std::string& requested_by) {
  for (Channel c : channels) {
    if (!demo.has(c)) {
      throw InputError(demo.channels_origin.empty() ? demo.name : demo.channels_origin,
                       "no channel '" + std::string(channel_name(c)) + "' (requested " +
                           requested_by + "); it has t," + join_channel_names(demo.channels));
    }
  }
}

}  // namespace seek
