# The one layer between seek.v1 messages and the core types; it validates what it converts.
seek_add_library(seek_convert
  HEADERS fit_convert.h json.h message_hash.h plan_convert.h refine_convert.h skill_convert.h
  SOURCES json.cpp message_hash.cpp skill_convert.cpp plan_convert.cpp refine_convert.cpp fit_convert.cpp
  DEPS seek_plan seek_learn seek_demonstration seek_base seek_proto
  PRIVATE_DEPS Eigen3::Eigen)
