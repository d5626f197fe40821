azt_library(io
  SOURCES atomic_file.cc gnuplot.cc log_writer.cc axis_remap.cc imu_log.cc
          kvh_csv.cc kvh_binary.cc tps_text.cc leica_gsi.cc file_kind.cc
          campaign.cc calibration_file.cc sha256.cc text_format.cc yaml_check.cc
          method.cc huge_pages.cc
  INTERNAL_HEADERS yaml_check.h decimal_field.h
  DEPS azt::models yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
