# The C++ RAII layer over Cyclone DDS's C API and seek's telemetry types, shared by seek-agent
# and seek-aggregator.
seek_add_library(seek_telemetry
  HEADERS dds.h fleet_flags.h outcome.h
  SOURCES dds.cpp qos.cpp outcome.cpp fleet_flags.cpp
  DEPS seek_telemetry_types seek_proto CycloneDDS::ddsc CLI11::CLI11
  PRIVATE_DEPS seek_base)
