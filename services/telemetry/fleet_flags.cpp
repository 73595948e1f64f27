#include "services/telemetry/fleet_flags.h"

namespace seek::telemetry {

void add_fleet_flags(CLI::App& app, FleetSettings& fleet, const std::string& fleet_help) {
  const std::string group = "Fleet telemetry (Cyclone DDS)";
  app.add_option("--dds-domain", fleet.domain, "DDS domain id of the fleet (0-232)")
      ->envname("SEEK_DDS_DOMAIN")
      ->check(CLI::Range(0, 232))
      ->capture_default_str()
      ->group(group);
  app.add_option("--fleet", fleet.fleet, fleet_help)
      ->envname("SEEK_FLEET")
      ->capture_default_str()
      ->group(group);
  app.add_option("--dds-config", fleet.config,
                 "Cyclone DDS XML configuration, a file or inline (deploy/cyclonedds/*.xml); "
                 "default: CYCLONEDDS_URI, else Cyclone's defaults")
      ->envname("SEEK_DDS_CONFIG")
      ->group(group);
  app.add_option("--fleet-credentials", fleet.credentials,
                 "Secure fleet: this member's folder from deploy/pki/seek-pki (DDS Security: "
                 "authenticated, access controlled, encrypted; outcomes signed). Default: a "
                 "plain fleet, for one host on loopback")
      ->envname("SEEK_FLEET_CREDENTIALS")
      ->group(group);
}

}  // namespace seek::telemetry
