# Generated protobuf and gRPC code for seek.v1. protobuf_generate is called from here so that
# seek/v1/x.proto generates seek/v1/x.pb.h under this binary directory (see BUILD.md).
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
