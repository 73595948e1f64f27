# seek-sim: the MuJoCo cell that plays the KRC over FRI, and the scripted blind demonstrator.
seek_add_library(seek_sim
  SOURCES scene.cpp cell.cpp krc.cpp campaign.cpp demonstrator.cpp
  DEPS seek_fri seek_learn mujoco::mujoco Eigen3::Eigen)
seek_add_executable(seek-sim SOURCES main.cpp DEPS seek_sim seek_proto CLI11::CLI11)
