# The tiers, checked from the includes: a program's folder includes only libraries, never
# another program's folder, and a library includes no program at all. Every folder with
# sources must be named here, so a new one is placed in a tier when it is made.
#   cmake -DSOURCE_DIR=<tree> -P program_folders.cmake
cmake_minimum_required(VERSION 3.25)
set(programs robot_agent services/aggregator services/sim services/planner/server clients/seekctl)
set(libraries services/base services/records services/fri services/kinematics
    services/demonstration services/rpc services/telemetry services/planner/learn
    services/planner/plan services/planner/convert services/plot)

# The listed folder `file` lies in, or "" for none.
function(tier_folder_of file out)
  set(found "")
  foreach(folder IN LISTS programs libraries)
    if(file MATCHES "^${folder}/")
      set(found ${folder})
    endif()
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

set(problems "")
file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR}
     ${SOURCE_DIR}/services/*.h ${SOURCE_DIR}/services/*.cpp
     ${SOURCE_DIR}/robot_agent/*.h ${SOURCE_DIR}/robot_agent/*.cpp
     ${SOURCE_DIR}/clients/*.h ${SOURCE_DIR}/clients/*.cpp)
foreach(source IN LISTS sources)
  tier_folder_of(${source} own)
  if(own STREQUAL "")
    string(APPEND problems "  ${source}: its folder is in no tier; name it in ${CMAKE_CURRENT_LIST_FILE}\n")
    continue()
  endif()
  file(STRINGS ${SOURCE_DIR}/${source} lines REGEX "^#include \"")
  set(line_number 0)
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" header "${line}")
    tier_folder_of(${header} theirs)
    if(theirs STREQUAL "" OR theirs STREQUAL own OR NOT theirs IN_LIST programs)
      continue()
    endif()
    if(own IN_LIST programs)
      set(why "a program's folder includes only libraries")
    else()
      set(why "a library includes no program")
    endif()
    string(APPEND problems "  ${source} includes ${header}: ${why}; move what both need into a "
                           "library under services/\n")
  endforeach()
endforeach()
if(problems)
  message(FATAL_ERROR "Tiers crossed:\n${problems}")
endif()
list(LENGTH sources count)
message(STATUS "${count} sources: no program folder includes another")
