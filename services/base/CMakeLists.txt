# seek's base library, used by every process: errors, channel names, planner names, content
# hashes, reproducible random numbers, the clock, CSV tables and number formatting.
seek_add_library(seek_base
  HEADERS channel.h content_hash.h csv_table.h error.h files.h number_format.h planner_names.h random.h wall_clock.h
          ziggurat_tables.inc
  SOURCES error.cpp files.cpp channel.cpp content_hash.cpp random.cpp csv_table.cpp planner_names.cpp
  PRIVATE_DEPS OpenSSL::Crypto)
