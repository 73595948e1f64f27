#pragma once
// One member's credentials in a secure fleet: the folder deploy/pki/seek-pki makes for a robot
// or an aggregator (cert.pem, key.pem, permissions.p7s, and the fleet's identity_ca.pem,
// permissions_ca.pem, governance.p7s and crl.pem). A participant given them joins with
// Cyclone's DDS Security plugins: authenticated, access controlled, encrypted.

#include <dds/dds.h>

#include <string>

namespace seek::telemetry {

class FleetCredentials {
 public:
  // Throws InputError naming the folder or the missing file, and saying how to make it.
  explicit FleetCredentials(std::string folder);

  const std::string& folder() const { return folder_; }
  std::string file(const char* name) const { return folder_ + "/" + name; }
  // "robot" or "aggregator" (the role file).
  const std::string& role() const { return role_; }
  // The certificate's CN: the robot id or the aggregator's name.
  const std::string& name() const { return name_; }

  // Throws InputError unless the role is `role` (what `program` needs to run).
  void require_role(const std::string& role, const std::string& program) const;

  // Sets the DDS Security properties (plugins, CAs, identity, governance, permissions, CRL)
  // on a participant QoS.
  void apply_to(dds_qos_t* participant_qos) const;

 private:
  std::string folder_, role_, name_;
};

// The folder holding Cyclone's security plugins (Debian: libddsc0debian's own library folder).
// Throws InputError if this build found none.
std::string security_plugin_folder();

}  // namespace seek::telemetry
