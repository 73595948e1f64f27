# seek-aggregator: the fleet's outcomes over DDS into SQLite, and statistics over gRPC.
# statistics.{h,cpp} is pure (records in, rows out) and shared with seekctl stats.
seek_add_library(seek_statistics
  SOURCES statistics.cpp
  DEPS seek_proto seek_common Eigen3::Eigen)
