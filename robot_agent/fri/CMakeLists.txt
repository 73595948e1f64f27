# FRI 1.x: packets, the robot-program handshake, link statistics, UDP endpoints.
seek_add_library(seek_fri
  SOURCES packets.cpp handshake.cpp link_statistics.cpp udp.cpp
  DEPS Eigen3::Eigen)
