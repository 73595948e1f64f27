# Generated protobuf and gRPC code for seek.v1. protobuf_generate is called from here so that
# seek/v1/x.proto generates seek/v1/x.pb.h under this binary directory: CMake 3.25 always passes -I of the calling directory.
add_library(seek_proto STATIC
  seek/v1/demonstration.proto
  seek/v1/skill.proto
  seek/v1/plan.proto
  seek/v1/planner.proto
  seek/v1/campaign.proto
  seek/v1/agent.proto
  seek/v1/aggregator.proto
  grpc/health/v1/health.proto)
target_link_libraries(seek_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(seek_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET seek_proto LANGUAGE cpp)
protobuf_generate(TARGET seek_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>")

# Client stubs of gRPC's reflection protocol, for tests only (see the .proto).
add_library(seek_reflection_client_proto STATIC grpc/reflection/v1alpha/reflection.proto)
target_link_libraries(seek_reflection_client_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(seek_reflection_client_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET seek_reflection_client_proto LANGUAGE cpp)
protobuf_generate(TARGET seek_reflection_client_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>")

# DDS telemetry types (C, by idlc). idlc_generate makes an INTERFACE library whose C sources
# would compile into every consumer with its flags; one static library compiles them once,
# without seek's warnings-as-errors (generated code).
# Appendable: a newer agent may add fields at the end and still talk to an older aggregator.
idlc_generate(TARGET seek_telemetry_idl BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR} DEFAULT_EXTENSIBILITY appendable
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/seek/telemetry/telemetry.idl)
add_library(seek_telemetry_types STATIC)
target_link_libraries(seek_telemetry_types PRIVATE seek_telemetry_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(seek_telemetry_types SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
