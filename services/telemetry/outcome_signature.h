#pragma once
// Binds an outcome's robot_id to the robot that published it. Cyclone 0.10 does not tell a
// reader which authenticated identity wrote a sample (the sample info carries a publication
// handle, the participant's discovery data no subject name), so each robot signs its outcomes
// with its identity key and the aggregator verifies them before storing: the certificate must
// chain to the fleet's identity CA, not be revoked (CRL) or expired, and carry CN = robot_id.
//
// What is signed: the serialised TrialRecord the sample carries, the bytes the aggregator
// parses and stores, so published_at, which changes on every republication, is outside it.

#include <openssl/types.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "seek/telemetry/telemetry.h"
#include "seek/v1/agent.pb.h"
#include "services/telemetry/fleet_credentials.h"

namespace seek::telemetry {

struct OpenSslDeleter {
  void operator()(EVP_PKEY* key) const;
  void operator()(X509* certificate) const;
  void operator()(X509_STORE* store) const;
};
template <class T>
using OpenSslPtr = std::unique_ptr<T, OpenSslDeleter>;

class OutcomeSigner {
 public:
  // Reads cert.pem and key.pem. Throws InputError naming the file.
  explicit OutcomeSigner(const FleetCredentials& credentials);
  const std::string& certificate_pem() const { return certificate_pem_; }
  std::vector<unsigned char> sign(const std::string& bytes) const;

 private:
  std::string certificate_pem_;
  OpenSslPtr<EVP_PKEY> key_;
};

enum class Verdict {
  kValid,
  kUnsigned,      // no certificate or no signature
  kUntrusted,     // unreadable, not issued by the fleet's CA, or not yet valid
  kRevoked,       // on the fleet's CRL
  kExpired,       // past its notAfter
  kWrongRobot,    // valid, but for another robot id
  kBadSignature,  // the signature does not match the record
};
const char* verdict_name(Verdict verdict);  // "valid", "unsigned", ... (metric labels)

class OutcomeVerifier {
 public:
  // Reads identity_ca.pem and crl.pem; crl.pem is read again when it changes (seek-pki
  // revoke, then copy it here), so revoking needs no restart. Throws InputError naming a file.
  explicit OutcomeVerifier(const FleetCredentials& credentials);
  ~OutcomeVerifier();
  // `record` is to_record(sample): the robot it names must be the certificate's.
  Verdict verify(const seek_telemetry_TrialOutcome& sample, const v1::TrialRecord& record);

 private:
  struct Signer {
    Verdict verdict;
    std::string name;
    OpenSslPtr<X509> certificate;
    std::chrono::steady_clock::time_point checked;
  };
  void reload_crl_if_changed();
  const Signer& signer_of(const std::string& pem);

  std::string ca_file_, crl_file_;
  std::int64_t crl_mtime_ns_ = -1;
  OpenSslPtr<X509_STORE> store_;
  // Certificates already checked (a robot sends the same one with every outcome); checked
  // again after a minute, so expiry is noticed. Bounded: cleared when full.
  std::map<std::string, Signer> signers_;
};

}  // namespace seek::telemetry
