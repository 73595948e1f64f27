# The control side of seek-agent: pure, real-time safe laws and state machines (no I/O, no threads).
seek_add_library(seek_control
  SOURCES types.cpp trajectory.cpp search_controller.cpp trial_runner.cpp
  DEPS seek_fri seek_common Eigen3::Eigen)
