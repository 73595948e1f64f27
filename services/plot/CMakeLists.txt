# seek's figures as SVG: the drawing layer (svg) and the figures of skills, plans and traces.
seek_add_library(seek_plot
  HEADERS figures.h svg.h
  SOURCES svg.cpp figures.cpp
  DEPS seek_records seek_plan seek_learn Eigen3::Eigen
  PRIVATE_DEPS seek_base)
