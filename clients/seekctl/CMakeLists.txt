# seekctl: the command-line client of the planner and the aggregator, and of files.
seek_add_executable(seekctl
  HEADERS aggregator_options.h commands.h dashboard_client.h documents.h remote.h skill_summary.h tables.h
  SOURCES main.cpp documents.cpp remote.cpp fit_command.cpp plan_command.cpp score_command.cpp
          health_command.cpp plot_command.cpp stats_command.cpp fleet_commands.cpp aggregator_options.cpp tables.cpp
          skill_summary.cpp verify_command.cpp skill_commands.cpp dashboard_client.cpp outcomes_command.cpp
  DEPS seek_convert seek_plot seek_records seek_rpc seek_plan seek_learn seek_demonstration seek_base
       seek_telemetry seek_proto CLI11::CLI11 gRPC::grpc++ PkgConfig::httplib)
