#include "services/telemetry/fleet_identity.h"

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "services/base/error.h"
#include "services/telemetry/fleet_credentials.h"

namespace seek::telemetry {

void OpenSslDeleter::operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
void OpenSslDeleter::operator()(X509* certificate) const { X509_free(certificate); }
void OpenSslDeleter::operator()(X509_STORE* store) const { X509_STORE_free(store); }

namespace {

constexpr std::size_t kMaxMembers = 4096;
constexpr auto kRecheck = std::chrono::minutes(1);

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw InputError(path, "cannot read it (fleet credentials, made by deploy/pki/seek-pki)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct BioDeleter {
  void operator()(BIO* bio) const { BIO_free(bio); }
};
using Bio = std::unique_ptr<BIO, BioDeleter>;

Bio memory(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

OpenSslPtr<X509> certificate_of(const std::string& pem) {
  Bio bio = memory(pem);
  return OpenSslPtr<X509>(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
}

struct DigestContext {
  EVP_MD_CTX* context = EVP_MD_CTX_new();
  ~DigestContext() { EVP_MD_CTX_free(context); }
};

const unsigned char* data_of(std::string_view bytes) {
  return reinterpret_cast<const unsigned char*>(bytes.data());
}

}  // namespace

IdentitySigner::IdentitySigner(const FleetCredentials& credentials)
    : certificate_pem_(read_file(credentials.file("cert.pem"))) {
  const std::string key_pem = read_file(credentials.file("key.pem"));
  Bio bio = memory(key_pem);
  key_.reset(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key_) throw InputError(credentials.file("key.pem"), "not a PEM private key");
}

std::vector<unsigned char> IdentitySigner::sign(std::string_view bytes) const {
  DigestContext digest;
  std::size_t length = 0;
  if (EVP_DigestSignInit(digest.context, nullptr, EVP_sha256(), nullptr, key_.get()) != 1 ||
      EVP_DigestSign(digest.context, nullptr, &length, data_of(bytes), bytes.size()) != 1) {
    throw std::runtime_error("OpenSSL could not sign with the fleet identity key");
  }
  std::vector<unsigned char> signature(length);
  if (EVP_DigestSign(digest.context, signature.data(), &length, data_of(bytes), bytes.size()) !=
      1) {
    throw std::runtime_error("OpenSSL could not sign with the fleet identity key");
  }
  signature.resize(length);
  return signature;
}

const char* verdict_name(Verdict verdict) {
  switch (verdict) {
    case Verdict::kValid:
      return "valid";
    case Verdict::kUnsigned:
      return "unsigned";
    case Verdict::kUntrusted:
      return "untrusted";
    case Verdict::kRevoked:
      return "revoked";
    case Verdict::kExpired:
      return "expired";
    case Verdict::kWrongRobot:
      return "wrong_robot";
    case Verdict::kNotASigner:
      return "not_a_signer";
    case Verdict::kBadSignature:
      return "bad_signature";
  }
  return "unknown";
}

CertificateChecker::CertificateChecker(std::string ca_file, std::string crl_file)
    : ca_file_(std::move(ca_file)), crl_file_(std::move(crl_file)) {
  reload_crl_if_changed();
}

CertificateChecker::~CertificateChecker() = default;

void CertificateChecker::reload_crl_if_changed() {
  struct stat status {};
  if (::stat(crl_file_.c_str(), &status) != 0) {
    if (store_) return;  // keep the CRL already read
    throw InputError(crl_file_, "cannot read the fleet's CRL (seek-pki makes it)");
  }
  const std::int64_t mtime_ns =
      static_cast<std::int64_t>(status.st_mtim.tv_sec) * 1000000000 + status.st_mtim.tv_nsec;
  if (mtime_ns == crl_mtime_ns_) return;
  OpenSslPtr<X509_STORE> store(X509_STORE_new());
  OpenSslPtr<X509> ca = certificate_of(read_file(ca_file_));
  if (!ca || X509_STORE_add_cert(store.get(), ca.get()) != 1) {
    throw InputError(ca_file_, "not the fleet's identity CA certificate (PEM)");
  }
  const std::string crl_pem = read_file(crl_file_);  // the BIO reads it in place
  Bio bio = memory(crl_pem);
  X509_CRL* crl = PEM_read_bio_X509_CRL(bio.get(), nullptr, nullptr, nullptr);
  if (!crl) {
    if (store_) return;  // half-copied: keep the one we have, try again next time
    throw InputError(crl_file_, "not a PEM certificate revocation list");
  }
  X509_STORE_add_crl(store.get(), crl);
  X509_CRL_free(crl);
  X509_STORE_set_flags(store.get(), X509_V_FLAG_CRL_CHECK);
  store_ = std::move(store);
  crl_mtime_ns_ = mtime_ns;
  members_.clear();
}

const Member& CertificateChecker::check(const std::string& pem) {
  reload_crl_if_changed();
  const auto now = std::chrono::steady_clock::now();
  auto found = members_.find(pem);
  if (found != members_.end() && now - found->second.checked < kRecheck) return found->second;
  if (members_.size() >= kMaxMembers) members_.clear();
  Member member{Verdict::kUntrusted, "", false, certificate_of(pem), now};
  if (member.certificate) {
    std::unique_ptr<X509_STORE_CTX, void (*)(X509_STORE_CTX*)> context(X509_STORE_CTX_new(),
                                                                       X509_STORE_CTX_free);
    X509_STORE_CTX_init(context.get(), store_.get(), member.certificate.get(), nullptr);
    if (X509_verify_cert(context.get()) == 1) {
      member.verdict = Verdict::kValid;
    } else {
      const int error = X509_STORE_CTX_get_error(context.get());
      member.verdict = error == X509_V_ERR_CERT_REVOKED       ? Verdict::kRevoked
                       : error == X509_V_ERR_CERT_HAS_EXPIRED ? Verdict::kExpired
                                                              : Verdict::kUntrusted;
    }
    char name[256] = {};
    if (X509_NAME_get_text_by_NID(X509_get_subject_name(member.certificate.get()), NID_commonName,
                                  name, sizeof name) > 0) {
      member.name = name;
    }
    member.code_signing = (X509_get_extension_flags(member.certificate.get()) & EXFLAG_XKUSAGE) &&
                          (X509_get_extended_key_usage(member.certificate.get()) & XKU_CODE_SIGN);
  }
  return members_.insert_or_assign(pem, std::move(member)).first->second;
}

bool signature_matches(X509* certificate, std::string_view bytes,
                       std::span<const unsigned char> signature) {
  DigestContext digest;
  return EVP_DigestVerifyInit(digest.context, nullptr, EVP_sha256(), nullptr,
                              X509_get0_pubkey(certificate)) == 1 &&
         EVP_DigestVerify(digest.context, signature.data(), signature.size(), data_of(bytes),
                          bytes.size()) == 1;
}

}  // namespace seek::telemetry
