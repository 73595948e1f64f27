# seek-aggregator: the fleet's outcomes over DDS into SQLite or PostgreSQL, and statistics over
# gRPC.
# statistics.{h,cpp} is pure (records in, rows out) and shared with seekctl stats.
seek_add_library(seek_statistics
  HEADERS statistics.h
  SOURCES statistics.cpp
  DEPS seek_proto
  PRIVATE_DEPS seek_base Eigen3::Eigen)
seek_add_library(seek_aggregator
  HEADERS aggregator_server.h fleet_listener.h skill_registry.h trial_store.h
          sqlite_trial_store.h postgres_trial_store.h trial_sql.h
  SOURCES trial_sql.cpp sqlite_trial_store.cpp postgres_trial_store.cpp open_trial_store.cpp
          skill_registry.cpp fleet_listener.cpp aggregator_server.cpp
  DEPS seek_statistics seek_telemetry seek_rpc seek_proto prometheus-cpp::core
  PRIVATE_DEPS SQLiteCpp PkgConfig::pqxx seek_convert seek_base spdlog::spdlog)
seek_add_executable(seek-aggregator SOURCES main.cpp DEPS seek_aggregator seek_rpc seek_telemetry seek_base CLI11::CLI11)
