#pragma once
// A fleet member's identity (deploy/pki/seek-pki): signing with its key, and checking another
// member's certificate against the fleet's identity CA and CRL. Robots sign their outcomes
// (outcome_signature.h), aggregators the skill versions they serve (skill_signature.h).

#include <openssl/types.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace seek::telemetry {

class FleetCredentials;

struct OpenSslDeleter {
  void operator()(EVP_PKEY* key) const;
  void operator()(X509* certificate) const;
  void operator()(X509_STORE* store) const;
};
template <class T>
using OpenSslPtr = std::unique_ptr<T, OpenSslDeleter>;

// Signs with a member's identity key (ECDSA over SHA-256).
class IdentitySigner {
 public:
  // Reads cert.pem and key.pem. Throws InputError naming the file.
  explicit IdentitySigner(const FleetCredentials& credentials);
  const std::string& certificate_pem() const { return certificate_pem_; }
  std::vector<unsigned char> sign(std::string_view bytes) const;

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
  kNotASigner,    // valid, but not a member that may sign this (a skill signed by a robot)
  kBadSignature,  // the signature does not match the bytes: they were changed after signing
};
const char* verdict_name(Verdict verdict);  // "valid", "unsigned", ... (metric labels)

// One member's certificate as the fleet sees it now.
struct Member {
  Verdict verdict = Verdict::kUntrusted;  // kValid, kUntrusted, kRevoked or kExpired
  std::string name;                       // its CN
  bool code_signing = false;              // its extended key usage allows signing code (skills)
  OpenSslPtr<X509> certificate;
  std::chrono::steady_clock::time_point checked;
};

// Checks certificates against identity_ca.pem and crl.pem. crl.pem is read again when it
// changes (seek-pki revoke, then copy it here), so revoking needs no restart. Not thread-safe.
class CertificateChecker {
 public:
  // Throws InputError naming a file that is missing or not what it should be.
  CertificateChecker(std::string ca_file, std::string crl_file);
  ~CertificateChecker();
  // Certificates already checked are remembered for a minute (a robot sends the same one with
  // every outcome), then checked again, so expiry is noticed. Bounded: cleared when full.
  const Member& check(const std::string& pem);

 private:
  void reload_crl_if_changed();

  std::string ca_file_, crl_file_;
  std::int64_t crl_mtime_ns_ = -1;
  OpenSslPtr<X509_STORE> store_;
  std::map<std::string, Member> members_;
};

// Whether `signature` is `certificate`'s key's signature of `bytes`.
bool signature_matches(X509* certificate, std::string_view bytes,
                       std::span<const unsigned char> signature);

}  // namespace seek::telemetry
