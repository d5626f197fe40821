azt_library(io
  SOURCES atomic_file.cc log_writer.cc axis_remap.cc imu_log.cc kvh_csv.cc
  DEPS azt::models yaml-cpp nlohmann_json::nlohmann_json)
