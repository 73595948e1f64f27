# seek's figures as SVG: the drawing layer (svg) and the figures of skills, plans and traces.
seek_add_library(seek_plot
  SOURCES svg.cpp trace.cpp figures.cpp
  DEPS seek_plan Eigen3::Eigen)
