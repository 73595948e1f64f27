# The planner's pure core (learn/, plan/: no I/O, no threads), its conversion layer to
# seek.v1 messages (convert/), and the gRPC server around them (server/).
seek_add_library(seek_learn
  SOURCES
    learn/search_frame.cpp
    learn/gaussian.cpp
    learn/mixture_fit.cpp
    learn/skill.cpp
    learn/fit_skill.cpp
  DEPS seek_demonstration seek_common Eigen3::Eigen)

seek_add_library(seek_plan
  SOURCES
    plan/sampling.cpp
    plan/nearest_neighbours.cpp
    plan/itinerary.cpp
    plan/savitzky_golay.cpp
    plan/ergodic_metric.cpp
    plan/time_parameterisation.cpp
    plan/feed_forward.cpp
    plan/paths.cpp
    plan/ergodic.cpp
    plan/score.cpp
    plan/planner.cpp
  DEPS seek_learn nanoflann::nanoflann NLopt::nlopt)

seek_add_library(seek_convert
  SOURCES convert/json.cpp convert/message_hash.cpp convert/skill_convert.cpp convert/plan_convert.cpp convert/fit_convert.cpp
  DEPS seek_learn seek_plan seek_proto)

# The gRPC shell: seek-planner.
seek_add_library(seek_planner_server
  SOURCES server/planner_service.cpp server/planner_server.cpp
  DEPS seek_service_host seek_convert seek_plan)
seek_add_executable(seek-planner SOURCES server/main.cpp DEPS seek_planner_server CLI11::CLI11)
