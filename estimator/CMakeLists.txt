# The estimator: Euler baseline, Ceres batch adjustment, statistics, Allan
# deviation. Depends on io and models, never on sim.
azt_library(estimator
  SOURCES
    result.cc
  DEPS azt::io azt::models Ceres::ceres)
