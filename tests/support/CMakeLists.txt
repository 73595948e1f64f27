# What tests share, each piece with only the layers it needs.
seek_add_library(seek_test_process
  HEADERS process.h background_process.h eventually.h tls_certificates.h postgres_server.h
    patroni_cluster.h
    fleet_pki.h
  SOURCES process.cpp tls_certificates.cpp
  DEPS GTest::gtest)
target_compile_definitions(seek_test_process PRIVATE SEEK_BINARY_DIR="${PROJECT_BINARY_DIR}")

seek_add_library(seek_test_files HEADERS dds_config.h matrix_fixture.h)
seek_add_library(seek_test_journals HEADERS journalled.h DEPS seek_records)
seek_add_library(seek_test_aggregator_client HEADERS aggregator_client.h DEPS seek_proto gRPC::grpc++)
seek_add_library(seek_test_skills HEADERS skills.h DEPS seek_learn)
seek_add_library(seek_test_example_skill
  HEADERS example_skill.h
  SOURCES example_skill.cpp
  DEPS seek_learn
  PRIVATE_DEPS seek_convert seek_base seek_proto)
target_compile_definitions(seek_test_example_skill PRIVATE SEEK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Linking it replaces the program's allocation functions with counting ones.
seek_add_library(seek_test_allocation_guard
  HEADERS allocation_guard.h
  SOURCES allocation_guard.cpp
  PRIVATE_DEPS Eigen3::Eigen)
seek_add_library(seek_test_fri_remote HEADERS fri_test_remote.h DEPS seek_fri)
# The agent's trial runner closed over the simulated cell, in-process.
seek_add_library(seek_test_control_loop HEADERS control_loop.h DEPS seek_control seek_sim)
