azt_library(models
  SOURCES earth.cc
  DEPS Eigen3::Eigen ${GeographicLib_LIBRARIES})
target_include_directories(azt_models SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})
