# seek-sim: the KRC's end of the FRI link, a peer of seek-agent. A MuJoCo cell that plays the
# controller, its scenes and campaigns, and the scripted blind teacher. It knows the FRI wire
# format and the demonstration model, never the agent or its controller.
seek_add_library(seek_sim
  HEADERS arm.h campaign.h catch_map.h cell.h contact.h demonstrator.h fault_injection.h krc.h krc_loop.h
    program_move.h scene.h wrist_sensor.h
  SOURCES arm.cpp contact.cpp scene.cpp cell.cpp catch_map.cpp krc.cpp program_move.cpp campaign.cpp
    krc_loop.cpp fault_injection.cpp demonstrator.cpp wrist_sensor.cpp
  DEPS seek_fri seek_kinematics seek_demonstration seek_records seek_base Eigen3::Eigen
  PRIVATE_DEPS mujoco::mujoco)
seek_add_executable(seek-sim SOURCES main.cpp DEPS seek_sim seek_fri seek_demonstration seek_base seek_proto CLI11::CLI11)
