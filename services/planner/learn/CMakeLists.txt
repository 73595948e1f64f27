# Demonstrations to a skill: search frame, Gaussians, EM with BIC, the dynamics model.
seek_add_library(seek_learn
  HEADERS fit_skill.h gaussian.h mixture_fit.h refine.h search_frame.h skill.h
  SOURCES search_frame.cpp gaussian.cpp mixture_fit.cpp skill.cpp fit_skill.cpp refine.cpp
  DEPS seek_demonstration seek_base Eigen3::Eigen)
