# The control side of seek-agent: pure, real-time safe laws and state machines (no I/O, no threads).
seek_add_library(seek_control
  HEADERS search_controller.h trajectory.h trial_runner.h types.h
  SOURCES types.cpp trajectory.cpp search_controller.cpp trial_runner.cpp
  DEPS seek_fri seek_kinematics Eigen3::Eigen
  PRIVATE_DEPS seek_base)
