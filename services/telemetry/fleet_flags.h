#pragma once
// --dds-domain, --fleet, --dds-config and --fleet-credentials, shared by seek-agent and
// seek-aggregator (also from SEEK_DDS_DOMAIN, SEEK_FLEET, SEEK_DDS_CONFIG,
// SEEK_FLEET_CREDENTIALS), so both ends of a fleet are set up alike.

#include <CLI/CLI.hpp>

#include "services/telemetry/dds.h"

namespace seek::telemetry {

// `fleet_help` says what the fleet name does for this program.
void add_fleet_flags(
    CLI::App& app, FleetSettings& fleet,
    const std::string& fleet_help = "Fleet name: the DDS partition agents and aggregator share");

}  // namespace seek::telemetry
