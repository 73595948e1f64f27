# seek-agent: the FRI remote shell around the control library.
seek_add_library(seek_agent
  HEADERS agent.h config.h flight_recorder.h fri_cycle.h fri_trace.h latest_value.h options.h plan_client.h
    realtime_io.h realtime_thread.h skill_admission.h spsc_queue.h task_frame.h telemetry_publisher.h
  SOURCES plan_client.cpp flight_recorder.cpp fri_cycle.cpp fri_trace.cpp realtime_io.cpp realtime_thread.cpp
    agent.cpp config.cpp options.cpp skill_admission.cpp task_frame.cpp telemetry_publisher.cpp
  DEPS seek_records seek_telemetry seek_control seek_fri seek_kinematics seek_plan seek_learn seek_rpc seek_proto
    CLI11::CLI11
  PRIVATE_DEPS seek_convert seek_plot seek_demonstration seek_base spdlog::spdlog gRPC::grpc++)
seek_add_executable(seek-agent SOURCES main.cpp
                    DEPS seek_agent seek_convert seek_learn seek_telemetry seek_rpc seek_base seek_proto CLI11::CLI11 spdlog::spdlog)
