# What every seek gRPC service runs in: the listener with health, reflection, TLS and metrics,
# the call wrapper (status codes, log line, metrics) and the shared command line.
seek_add_library(seek_service_host
  SOURCES call_metrics.cpp grpc_host.cpp host_flags.cpp
  DEPS seek_common spdlog::spdlog CLI11::CLI11 gRPC::grpc++ gRPC::grpc++_reflection prometheus-cpp::core
       prometheus-cpp::pull)
