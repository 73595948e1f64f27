#pragma once
// Binds an outcome's robot_id to the robot that published it. Cyclone 0.10 does not tell a
// reader which authenticated identity wrote a sample (the sample info carries a publication
// handle, the participant's discovery data no subject name), so each robot signs its outcomes
// with its identity key (fleet_identity.h) and the aggregator verifies them before storing:
// the certificate must chain to the fleet's identity CA, not be revoked (CRL) or expired, and
// carry CN = robot_id.
//
// What is signed: the serialised TrialRecord the sample carries, the bytes the aggregator
// parses and stores, so published_at, which changes on every republication, is outside it.

#include "seek/telemetry/telemetry.h"
#include "seek/v1/agent.pb.h"
#include "services/telemetry/fleet_credentials.h"
#include "services/telemetry/fleet_identity.h"

namespace seek::telemetry {

class OutcomeVerifier {
 public:
  // Reads identity_ca.pem and crl.pem. Throws InputError naming a file.
  explicit OutcomeVerifier(const FleetCredentials& credentials);
  // `record` is to_record(sample): the robot it names must be the certificate's.
  Verdict verify(const seek_telemetry_TrialOutcome& sample, const v1::TrialRecord& record);

 private:
  CertificateChecker members_;
};

}  // namespace seek::telemetry
