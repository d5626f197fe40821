# The simulator and Monte Carlo; drives the estimator, never the reverse.
azt_library(sim
  SOURCES sim_version.cc
  DEPS azt::estimator azt::io azt::models)
