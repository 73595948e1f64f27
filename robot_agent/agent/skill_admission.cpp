#include "robot_agent/agent/skill_admission.h"

#include <cmath>

#include "services/base/channel.h"
#include "services/base/error.h"
#include "services/telemetry/fleet_credentials.h"

namespace seek::agent {

// A skill that would press harder than the cell allows is refused before it reaches the arm:
// its demonstrators' press, and each dynamics component's mean wrench (what the plans' feed-
// forward is drawn from).
void check_skill_forces(const learn::Skill& skill, double force_limit, const std::string& source) {
  const auto refuse = [&](const std::string& component, double force) {
    throw InputError(source + ": " + component,
                     std::to_string(force) + " N exceeds trial.force_limit (" +
                         std::to_string(force_limit) +
                         " N): this cell may not press that hard; raise the limit if the "
                         "cell can, or teach the skill again with a lighter press");
  };
  if (skill.press.search > force_limit) refuse("press.search", skill.press.search);
  if (skill.press.seat > force_limit) refuse("press.seat", skill.press.seat);
  const learn::GaussianMixture wrench =
      skill.dynamics.joint.marginal(static_cast<Eigen::Index>(skill.motion.size()),
                                    static_cast<Eigen::Index>(skill.wrench.size()));
  for (size_t k = 0; k < wrench.components.size(); ++k) {
    double squared = 0;
    for (size_t i = 0; i < skill.wrench.size(); ++i) {
      const Channel ch = skill.wrench[i];
      if (ch == Channel::kFx || ch == Channel::kFy || ch == Channel::kFz)
        squared += std::pow(wrench.components[k].mean[static_cast<Eigen::Index>(i)], 2);
    }
    if (std::sqrt(squared) > force_limit)
      refuse("dynamics component " + std::to_string(k) + " mean force", std::sqrt(squared));
  }
}

SkillTrust skill_trust(const std::string& credentials_folder, bool allow_unsigned) {
  SkillTrust trust;
  trust.allow_unsigned = allow_unsigned;
  if (credentials_folder.empty()) return trust;
  const telemetry::FleetCredentials credentials(credentials_folder);
  trust.verifier = std::make_shared<telemetry::SkillVerifier>(credentials.file("identity_ca.pem"),
                                                              credentials.file("crl.pem"));
  return trust;
}

void check_skill_signature(const SkillTrust& trust, const v1::Skill& message,
                           const std::string& family, const std::string& source) {
  if (!trust.verifier) return;
  const v1::SkillSignature& signature = message.signature();
  if (trust.allow_unsigned && signature.value().empty() && signature.certificate().empty()) return;
  const telemetry::SkillCheck check = trust.verifier->verify(message);
  if (check.verdict != telemetry::Verdict::kValid)
    throw InputError(source + ": signature", check.reason());
  if (!family.empty() && signature.family() != family) {
    throw InputError(source + ": signature.family",
                     "is '" + signature.family() + "': the registry issued it as version " +
                         std::to_string(signature.version()) + " of another family than '" +
                         family + "', the skill_family this robot follows");
  }
}

}  // namespace seek::agent
