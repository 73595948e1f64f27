#include "services/planner/convert/fit_convert.h"

namespace seek::convert {

learn::FitOptions from_proto(const v1::FitOptions& message, const std::string& path) {
  learn::FitOptions options;
  options.motion = parse_channel_names({message.motion().begin(), message.motion().end()}, true,
                                       path + ".motion");
  options.wrench = parse_channel_names({message.wrench().begin(), message.wrench().end()}, false,
                                       path + ".wrench");
  if (message.rotation_length_scale() != 0)
    options.rotation_length_scale = message.rotation_length_scale();
  learn::FitSettings& s = options.settings;
  if (!message.components().empty())
    s.components = learn::ComponentCount::parse(message.components(), path + ".components");
  if (message.max_components() != 0)
    s.components.max_count = static_cast<int>(std::min(message.max_components(), 1000u));
  if (message.dynamics_components() != 0)
    s.dynamics_components = static_cast<int>(std::min(message.dynamics_components(), 1000u));
  s.resample_period = message.resample_period();
  if (message.em_restarts() != 0)
    s.em_restarts = static_cast<int>(std::min(message.em_restarts(), 1000u));
  s.seed = message.seed();
  return options;
}

v1::FitOptions to_proto(const learn::FitOptions& options) {
  v1::FitOptions out;
  for (Channel c : options.motion) out.add_motion(std::string(channel_name(c)));
  for (Channel c : options.wrench) out.add_wrench(std::string(channel_name(c)));
  out.set_rotation_length_scale(options.rotation_length_scale);
  const learn::FitSettings& s = options.settings;
  out.set_components(s.components.to_string());
  out.set_max_components(static_cast<std::uint32_t>(s.components.max_count));
  out.set_dynamics_components(static_cast<std::uint32_t>(s.dynamics_components));
  out.set_resample_period(s.resample_period);
  out.set_em_restarts(static_cast<std::uint32_t>(s.em_restarts));
  out.set_seed(s.seed);
  return out;
}

}  // namespace seek::convert
