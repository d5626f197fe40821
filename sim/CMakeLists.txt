# The simulator and Monte Carlo; drives the estimator, never the reverse.
azt_library(sim
  SOURCES scenario.cc trajectory.cc imu_errors.cc mt19937_64.cc simulator.cc
          monte_carlo.cc
          planner.cc mistakes.cc
  DEPS azt::estimator azt::io azt::models yaml-cpp
       nlohmann_json::nlohmann_json glog::glog)
