# The command line as a library (not installed, not exported): the verbs,
# their options, the help texts and the exit status, tested in tests/apps/.
add_library(azt_cli STATIC
  azt/cli.cc
  azt/commands.cc
  azt/common_flags.cc
  azt/cmd_allan.cc
  azt/cmd_calibrate.cc
  azt/cmd_inspect.cc
  azt/cmd_plan.cc
  azt/cmd_montecarlo.cc
  azt/cmd_process.cc
  azt/cmd_simulate.cc
  azt/cmd_version.cc
  azt/plots.cc
  azt/process_flags.cc)
target_include_directories(azt_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(azt_cli PUBLIC azt::sim azt::estimator azt::io
                      azt::models gflags glog::glog)
target_compile_definitions(azt_cli PRIVATE
                           AZT_VERSION_STRING="${PROJECT_VERSION}")

# main.cc alone: logging set up, argv handed to azt::cli::Run.
add_executable(azt azt/main.cc)
target_link_libraries(azt PRIVATE azt_cli)
install(TARGETS azt RUNTIME DESTINATION bin)
