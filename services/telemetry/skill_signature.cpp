#include "services/telemetry/skill_signature.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

namespace seek::telemetry {
namespace {

std::string signed_bytes(const v1::Skill& skill) {
  v1::Skill copy = skill;
  copy.mutable_signature()->clear_certificate();
  copy.mutable_signature()->clear_value();
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    copy.SerializeToCodedStream(&coded);
  }
  return bytes;
}

}  // namespace

void sign_skill(v1::Skill* skill, const std::string& family, std::uint32_t version, double now,
                const IdentitySigner& signer) {
  v1::SkillSignature* signature = skill->mutable_signature();
  signature->Clear();
  signature->set_family(family);
  signature->set_version(version);
  signature->set_signed_at(now);
  const std::vector<unsigned char> value = signer.sign(signed_bytes(*skill));
  signature->set_certificate(signer.certificate_pem());
  signature->set_value(value.data(), value.size());
}

std::string SkillCheck::reason() const {
  const std::string who = signer.empty() ? "its signer" : signer;
  switch (verdict) {
    case Verdict::kValid:
      return "";
    case Verdict::kUnsigned:
      return "unsigned: no fleet registry signed it; publish it (seekctl skills publish) and run "
             "the registry's copy (seekctl skills get, or follow its skill_family)";
    case Verdict::kBadSignature:
      return "tampered: its content, family or version changed after " + who +
             " signed it; get the version from the registry again";
    case Verdict::kUntrusted:
      return "unknown signer: " + who +
             "'s certificate is not issued by this fleet's identity CA (another fleet's "
             "registry, or a forged one)";
    case Verdict::kNotASigner:
    case Verdict::kWrongRobot:
      return "unknown signer: " + who +
             "'s certificate does not allow code signing: a robot's or an operator's, or an "
             "aggregator's made before seek-pki gave aggregators that (reissue it: seek-pki "
             "aggregator under a new name); only a registry may issue skills";
    case Verdict::kRevoked:
      return "revoked signer: " + who +
             "'s certificate is on the fleet's CRL; get the version again from a registry whose "
             "certificate is valid";
    case Verdict::kExpired:
      return "expired signer: " + who +
             "'s certificate is past its validity; renew it (seek-pki) and get the version "
             "again";
  }
  return "unknown verdict";
}

SkillVerifier::SkillVerifier(std::string ca_file, std::string crl_file)
    : members_(std::move(ca_file), std::move(crl_file)) {}

SkillCheck SkillVerifier::verify(const v1::Skill& skill) {
  const v1::SkillSignature& signature = skill.signature();
  if (signature.certificate().empty() || signature.value().empty()) return {};
  const Member& signer = members_.check(signature.certificate());
  SkillCheck check{signer.verdict, signer.name};
  if (signer.verdict != Verdict::kValid) return check;
  if (!signer.code_signing) {
    check.verdict = Verdict::kNotASigner;
    return check;
  }
  const std::string& value = signature.value();
  if (!signature_matches(signer.certificate.get(), signed_bytes(skill),
                         {reinterpret_cast<const unsigned char*>(value.data()), value.size()})) {
    check.verdict = Verdict::kBadSignature;
  }
  return check;
}

}  // namespace seek::telemetry
