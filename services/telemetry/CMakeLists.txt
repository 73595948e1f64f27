# The C++ RAII layer over Cyclone DDS's C API and seek's telemetry types, shared by seek-agent
# and seek-aggregator, and the fleet's identity: signed outcomes, signed skills.
seek_add_library(seek_telemetry
  HEADERS dds.h fleet_flags.h outcome.h fleet_credentials.h fleet_identity.h outcome_signature.h
          skill_signature.h
  SOURCES dds.cpp qos.cpp outcome.cpp fleet_flags.cpp fleet_credentials.cpp fleet_identity.cpp
          outcome_signature.cpp skill_signature.cpp
  DEPS seek_telemetry_types seek_proto CycloneDDS::ddsc CLI11::CLI11 OpenSSL::Crypto
  PRIVATE_DEPS seek_base)

# Cyclone's DDS Security plugins: Debian keeps them in libddsc0debian's own library folder.
find_path(SEEK_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian NO_DEFAULT_PATH)
if(NOT SEEK_DDS_SECURITY_PLUGIN_DIR)
  message(WARNING "Cyclone's DDS Security plugins were not found: secure fleets are refused")
  set(SEEK_DDS_SECURITY_PLUGIN_DIR "")
endif()
set_source_files_properties(fleet_credentials.cpp PROPERTIES
  COMPILE_DEFINITIONS "SEEK_DDS_SECURITY_PLUGIN_DIR=\"${SEEK_DDS_SECURITY_PLUGIN_DIR}\"")
