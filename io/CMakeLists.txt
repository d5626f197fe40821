azt_library(io
  SOURCES atomic_file.cc gnuplot.cc log_writer.cc
  DEPS azt::models yaml-cpp nlohmann_json::nlohmann_json)
