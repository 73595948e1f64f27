#include "services/telemetry/outcome_signature.h"

#include <string_view>

#include "services/telemetry/dds.h"
#include "services/telemetry/outcome.h"

namespace seek::telemetry {

OutcomeVerifier::OutcomeVerifier(const FleetCredentials& credentials)
    : members_(credentials.file("identity_ca.pem"), credentials.file("crl.pem")) {}

Verdict OutcomeVerifier::verify(const seek_telemetry_TrialOutcome& sample,
                                const v1::TrialRecord& record) {
  const std::string pem = text_of(sample.signer_certificate);
  if (pem.empty() || sample.signature._length == 0) return Verdict::kUnsigned;
  const Member& signer = members_.check(pem);
  if (signer.verdict != Verdict::kValid) return signer.verdict;
  if (signer.name != record.robot_id()) return Verdict::kWrongRobot;
  const std::string_view bytes(reinterpret_cast<const char*>(sample.record._buffer),
                               sample.record._length);
  return signature_matches(signer.certificate.get(), bytes,
                           {sample.signature._buffer, sample.signature._length})
             ? Verdict::kValid
             : Verdict::kBadSignature;
}

}  // namespace seek::telemetry
