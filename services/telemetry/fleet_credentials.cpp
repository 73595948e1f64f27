#include "services/telemetry/fleet_credentials.h"

#include <openssl/pem.h>
#include <openssl/x509.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "services/base/error.h"

namespace seek::telemetry {
namespace {

constexpr const char* kMemberFiles[] = {
    "cert.pem",           "key.pem",        "permissions.p7s", "identity_ca.pem",
    "permissions_ca.pem", "governance.p7s", "crl.pem",         "role"};

std::string common_name_of(const std::string& cert_file) {
  std::unique_ptr<FILE, int (*)(FILE*)> in(std::fopen(cert_file.c_str(), "r"), std::fclose);
  if (!in) throw InputError(cert_file, "cannot read this certificate");
  std::unique_ptr<X509, void (*)(X509*)> cert(PEM_read_X509(in.get(), nullptr, nullptr, nullptr),
                                              X509_free);
  if (!cert)
    throw InputError(cert_file, "not a PEM certificate (make it with deploy/pki/seek-pki)");
  char name[256] = {};
  if (X509_NAME_get_text_by_NID(X509_get_subject_name(cert.get()), NID_commonName, name,
                                sizeof name) <= 0) {
    throw InputError(cert_file, "the certificate's subject has no CN (the member's name)");
  }
  return name;
}

}  // namespace

std::string security_plugin_folder() {
  const std::string folder = SEEK_DDS_SECURITY_PLUGIN_DIR;
  if (folder.empty() || !std::filesystem::exists(folder + "/libdds_security_auth.so")) {
    throw InputError("--fleet-credentials",
                     "this seek was built without Cyclone's DDS Security plugins (Debian: "
                     "install libddsc0debian, which holds libdds_security_auth.so, and rebuild)");
  }
  return folder;
}

FleetCredentials::FleetCredentials(std::string folder) : folder_(std::move(folder)) {
  while (folder_.size() > 1 && folder_.back() == '/') folder_.pop_back();
  if (!std::filesystem::is_directory(folder_)) {
    throw InputError(folder_,
                     "not a folder of fleet credentials: make one with deploy/pki/seek-pki "
                     "robot|aggregator PKI_DIR NAME, then name PKI_DIR/members/NAME");
  }
  for (const char* name : kMemberFiles) {
    if (!std::filesystem::exists(file(name))) {
      throw InputError(file(name),
                       "missing from the fleet credentials (seek-pki makes it; copy the whole "
                       "member folder)");
    }
  }
  std::ifstream role_file(file("role"));
  std::getline(role_file, role_);
  if (role_ != "robot" && role_ != "aggregator") {
    throw InputError(file("role"), "says '" + role_ +
                                       "': DDS credentials are a robot's or an aggregator's "
                                       "(seek-pki robot|aggregator)");
  }
  name_ = common_name_of(file("cert.pem"));
}

void FleetCredentials::require_role(const std::string& role, const std::string& program) const {
  if (role_ != role) {
    throw InputError(folder_, "holds a " + role_ + "'s credentials (" + name_ + "); " + program +
                                  " needs a " + role + "'s: seek-pki " + role + " PKI_DIR NAME");
  }
}

void FleetCredentials::apply_to(dds_qos_t* qos) const {
  const std::string plugins = security_plugin_folder();
  const auto set = [qos](const std::string& name, const std::string& value) {
    dds_qset_prop(qos, name.c_str(), value.c_str());
  };
  const auto plugin = [&](const std::string& kind, const std::string& library,
                          const std::string& suffix) {
    set("dds.sec." + kind + ".library.path", plugins + "/libdds_security_" + library + ".so");
    set("dds.sec." + kind + ".library.init", "init_" + suffix);
    set("dds.sec." + kind + ".library.finalize", "finalize_" + suffix);
  };
  plugin("auth", "auth", "authentication");
  plugin("crypto", "crypto", "crypto");
  plugin("access", "ac", "access_control");
  const auto uri = [this](const char* name) { return "file:" + file(name); };
  set("dds.sec.auth.identity_ca", uri("identity_ca.pem"));
  set("dds.sec.auth.identity_certificate", uri("cert.pem"));
  set("dds.sec.auth.private_key", uri("key.pem"));
  set("org.eclipse.cyclonedds.sec.auth.crl", uri("crl.pem"));
  set("dds.sec.access.permissions_ca", uri("permissions_ca.pem"));
  set("dds.sec.access.governance", uri("governance.p7s"));
  set("dds.sec.access.permissions", uri("permissions.p7s"));
}

}  // namespace seek::telemetry
