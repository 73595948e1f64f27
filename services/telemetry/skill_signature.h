#pragma once
// Skills the fleet issued. A skill decides what forces the arm applies, so a robot of a secure
// fleet runs only a version that a seek-aggregator of the fleet signed when it served it. The
// signer's certificate must chain to the fleet's identity CA, not be revoked or expired, and
// allow code signing (seek-pki gives that extended key usage to aggregators only: a robot's
// key, or an operator's, cannot issue a skill).
//
// What is signed: the skill's deterministic serialisation with SkillSignature.certificate and
// .value empty, so its content (and content hash id), the family, the version and the time
// of signing are all covered. Editing any of them afterwards breaks the signature.

#include <cstdint>
#include <string>

#include "seek/v1/skill.pb.h"
#include "services/telemetry/fleet_identity.h"

namespace seek::telemetry {

// Signs `skill` as version `version` of `family`, at unix time `now`.
void sign_skill(v1::Skill* skill, const std::string& family, std::uint32_t version, double now,
                const IdentitySigner& signer);

struct SkillCheck {
  Verdict verdict = Verdict::kUnsigned;
  std::string signer;  // the certificate's CN, when it has one
  // Why a skill is refused, for a person: "unsigned: ...", "tampered: ...", "unknown signer:
  // ...", "revoked signer: ...", with what to do next. Empty when valid.
  std::string reason() const;
};

class SkillVerifier {
 public:
  // The fleet's identity CA and CRL (a member folder's identity_ca.pem and crl.pem). Throws
  // InputError naming a file.
  SkillVerifier(std::string ca_file, std::string crl_file);
  SkillCheck verify(const v1::Skill& skill);

 private:
  CertificateChecker members_;
};

}  // namespace seek::telemetry
