seek_add_executable(seekctl
  SOURCES main.cpp documents.cpp remote.cpp fit_command.cpp plan_command.cpp score_command.cpp
          health_command.cpp plot_command.cpp stats_command.cpp fleet_commands.cpp aggregator_options.cpp tables.cpp
          skill_summary.cpp
  DEPS seek_convert seek_plot seek_statistics seek_journal CLI11::CLI11 gRPC::grpc++)
