# The estimator: Euler baseline, Ceres batch adjustment, statistics, Allan
# deviation. Depends on io and models, never on sim.
azt_library(estimator
  SOURCES estimator_version.cc
          batch/preintegration.cc
          batch/statistics.cc
          batch/covariance.cc
          batch/problem.cc
  DEPS azt::io azt::models Ceres::ceres glog::glog)
