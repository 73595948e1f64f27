# FRI 1.x: packets, the robot-program handshake, link statistics, UDP endpoints. Both ends of
# the link use it: seek-agent and seek-sim.
seek_add_library(seek_fri
  HEADERS controller_fault.h handshake.h link_statistics.h packets.h peak_force.h udp.h
  SOURCES packets.cpp handshake.cpp link_statistics.cpp udp.cpp
  DEPS Eigen3::Eigen)
