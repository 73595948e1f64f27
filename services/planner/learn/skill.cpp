#include "services/planner/learn/skill.h"

#include <charconv>

#include "services/base/error.h"

namespace seek::learn {

ComponentCount ComponentCount::parse(const std::string& text, const std::string& option) {
  ComponentCount out;
  if (text == "auto") {
    out.automatic = true;
    return out;
  }
  int value = 0;
  const auto [ptr, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || ptr != text.data() + text.size() || value < 1 || value > 20) {
    throw InputError(option, "'" + text + "' is not a component count; expected 1..20 or auto");
  }
  out.count = value;
  return out;
}

std::string ComponentCount::to_string() const { return automatic ? "auto" : std::to_string(count); }

Eigen::VectorXd Skill::length_scales() const {
  Eigen::VectorXd scales(static_cast<Eigen::Index>(motion.size()));
  for (size_t i = 0; i < motion.size(); ++i) {
    scales[static_cast<Eigen::Index>(i)] = is_rotation(motion[i]) ? rotation_length_scale : 1.0;
  }
  return scales;
}

}  // namespace seek::learn
