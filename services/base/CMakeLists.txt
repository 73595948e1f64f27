# seek's base library, used by every process: errors, channel names, content hashes,
# reproducible random numbers, the clock, CSV tables.
seek_add_library(seek_common
  SOURCES error.cpp files.cpp channel.cpp content_hash.cpp random.cpp csv_table.cpp
  PRIVATE_DEPS OpenSSL::Crypto)
