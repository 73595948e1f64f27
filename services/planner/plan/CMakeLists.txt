# A skill to search plans: TSHIX, ergodic control and the baselines, timing and feed-forward.
seek_add_library(seek_plan
  HEADERS cancellation.h continuation.h density.h ergodic.h ergodic_metric.h feed_forward.h itinerary.h nearest_neighbours.h optimal_search.h paths.h
          planner.h sampling.h savitzky_golay.h score.h search_plan.h time_parameterisation.h
  SOURCES density.cpp continuation.cpp sampling.cpp nearest_neighbours.cpp itinerary.cpp savitzky_golay.cpp ergodic_metric.cpp
          time_parameterisation.cpp feed_forward.cpp optimal_search.cpp paths.cpp ergodic.cpp score.cpp planner.cpp
  DEPS seek_learn seek_demonstration seek_base Eigen3::Eigen
  PRIVATE_DEPS seek_records nanoflann::nanoflann NLopt::nlopt)
