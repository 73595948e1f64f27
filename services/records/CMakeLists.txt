# The records two programs share, read by one and written by another: the outcome journal, the
# trace CSV, the catch-map CSV, the outcome classes, and the statistics over trial records (the aggregator's GetStats
# and seekctl stats compute the same rows).
seek_add_library(seek_records
  HEADERS catch_map_file.h journal.h outcome_classes.h statistics.h trace_csv.h witnesses.h
  SOURCES catch_map_file.cpp journal.cpp outcome_classes.cpp statistics.cpp trace_csv.cpp
          witnesses.cpp
  DEPS seek_fri seek_proto Eigen3::Eigen
  PRIVATE_DEPS seek_base)
