# Generated protobuf and gRPC code for seek.v1. protobuf_generate is called from here so that
# seek/v1/x.proto generates seek/v1/x.pb.h under this binary directory (see BUILD.md).
add_library(seek_proto STATIC
  seek/v1/demonstration.proto
  seek/v1/skill.proto
  seek/v1/plan.proto)
target_link_libraries(seek_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(seek_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET seek_proto LANGUAGE cpp)
protobuf_generate(TARGET seek_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>")
