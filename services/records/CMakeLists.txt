# The records two programs share: file formats written by one and read by another.
seek_add_library(seek_records
  HEADERS catch_map_file.h
  SOURCES catch_map_file.cpp
  DEPS seek_base)
