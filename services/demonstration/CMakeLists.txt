# The demonstration data model and its CSV format: the planner fits them, the simulator's
# teacher and the agent's recording mode write them.
seek_add_library(seek_demonstration
  HEADERS demonstration.h demonstration_csv.h
  SOURCES demonstration.cpp demonstration_csv.cpp
  DEPS seek_base Eigen3::Eigen)
