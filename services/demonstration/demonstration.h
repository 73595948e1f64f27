#pragma once
// A human demonstration: timestamps plus named pose and wrench channels, SI units.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "services/base/channel.h"

namespace seek {

// The fewest samples a demonstration may have: enough for a speed estimate and a dynamics
// sample per step, and short of that it is almost certainly a truncated file.
inline constexpr Eigen::Index kMinDemonstrationSamples = 10;

struct Demonstration {
  std::string name;               // e.g. the file name
  std::string channels_origin;    // where the channel list came from, for messages ("a.csv:1")
  std::vector<Channel> channels;  // pose and wrench channels, in column order
  Eigen::VectorXd t;              // s, strictly increasing
  Eigen::MatrixXd values;         // one row per sample, one column per channel

  Eigen::Index samples() const { return t.size(); }
  std::optional<Eigen::Index> column(Channel channel) const;
  bool has(Channel channel) const { return column(channel).has_value(); }
};

// Names the place of sample `sample`, column `column` (-1 = the timestamp t) for an error
// message: "demo.csv:41: column 1 (t)" or "demonstrations[1].samples[40].t".
using SampleLocator = std::function<std::string(Eigen::Index sample, int column)>;

// Checks what every demonstration must satisfy, throwing InputError at the first violation:
// at least one pose channel, no duplicate channel, a value per channel and sample, at least
// kMinDemonstrationSamples samples, finite values, strictly increasing timestamps.
// `whole` names the demonstration itself (for errors not about one sample).
void validate_demonstration(const Demonstration& demo, const std::string& whole,
                            const SampleLocator& locate);

// Throws InputError naming demo.channels_origin unless the demonstration has every channel.
void require_channels(const Demonstration& demo, const std::vector<Channel>& channels,
                      const std::string& requested_by);

}  // namespace seek
