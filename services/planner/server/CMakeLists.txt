# seek-planner: the stateless gRPC planning service.
seek_add_library(seek_planner_server
  HEADERS planner_server.h planner_service.h
  SOURCES planner_service.cpp planner_server.cpp
  DEPS seek_rpc seek_proto
  PRIVATE_DEPS seek_convert seek_plan seek_learn seek_base spdlog::spdlog)
seek_add_executable(seek-planner SOURCES main.cpp DEPS seek_planner_server seek_rpc seek_base CLI11::CLI11)
