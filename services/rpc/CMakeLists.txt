# The RPC shell: what every seek gRPC service runs in (listener with health, reflection, TLS
# and metrics; the call wrapper and its access list of client identities; the shared command
# line), and the client channel with TLS and mTLS that seekctl and seek-agent open, one per
# replica of a service.
seek_add_library(seek_rpc
  HEADERS access_list.h bounded_call.h call.h call_metrics.h client_channel.h grpc_host.h host_flags.h replicas.h
  SOURCES access_list.cpp call_metrics.cpp client_channel.cpp grpc_host.cpp host_flags.cpp replicas.cpp
  DEPS seek_base gRPC::grpc++ prometheus-cpp::core spdlog::spdlog CLI11::CLI11
  PRIVATE_DEPS gRPC::grpc++_reflection prometheus-cpp::pull)
