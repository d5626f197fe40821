# The estimator: Euler baseline, Ceres batch adjustment, statistics, Allan
# deviation. Depends on io and models, never on sim.
azt_library(estimator
  SOURCES estimator_version.cc
          allan.cc chi_square.cc fft.cc psd.cc
  DEPS azt::io azt::models Ceres::ceres)
