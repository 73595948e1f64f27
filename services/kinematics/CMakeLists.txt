#The KUKA LWR4 +'s kinematics, and a Cartesian path walked through them: seek-sim reports the
#joints of an arm holding its tool pose, seek - agent checks a plan against the arm before it runs.
seek_add_library(
    seek_kinematics HEADERS lwr4.h path_check.h SOURCES lwr4.cpp path_check.cpp DEPS Eigen3::Eigen)
