# The command line is tested in-process through the azt_cli library
# (apps/azt/cli.h): apps.cli the library itself (dispatch, option parsing,
# the argument checks of every command, printed output), and
# cli_commands_test.cc the end-to-end checks of each command, one gtest case
# per ctest name apps.<name>. make_test_files writes the inspect inputs,
# `azt simulate` the campaigns, into scratch folders of this build tree.
add_executable(make_test_files make_test_files.cc)
target_link_libraries(make_test_files PRIVATE azt::io)

azt_test(apps cli DEPS azt_cli nlohmann_json::nlohmann_json)

add_executable(apps_cli_commands_test cli_commands_test.cc)
target_link_libraries(apps_cli_commands_test PRIVATE azt_cli
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(apps_cli_commands_test PRIVATE
  AZT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AZT_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  AZT_MAKE_TEST_FILES="$<TARGET_FILE:make_test_files>")
add_dependencies(apps_cli_commands_test make_test_files)

# azt_cli_check(NAME [FIXTURES_SETUP f...] [FIXTURES_REQUIRED f...]
#               [DEPENDS test...] [LABELS l...]): ctest apps.NAME runs the
# gtest case Apps.NAME of cli_commands_test.cc with those test properties.
function(azt_cli_check name)
  cmake_parse_arguments(ARG "" ""
                        "FIXTURES_SETUP;FIXTURES_REQUIRED;DEPENDS;LABELS" ${ARGN})
  add_test(NAME apps.${name} COMMAND apps_cli_commands_test
           --gtest_filter=Apps.${name})
  # Exactly the one case ran and passed (a filter that matches nothing
  # would pass silently).
  set_tests_properties(apps.${name} PROPERTIES
                       PASS_REGULAR_EXPRESSION "\\[  PASSED  \\] 1 test\\.")
  foreach(property FIXTURES_SETUP FIXTURES_REQUIRED DEPENDS LABELS)
    if(ARG_${property})
      set_tests_properties(apps.${name} PROPERTIES
                           ${property} "${ARG_${property}}")
    endif()
  endforeach()
endfunction()

# Help and dispatch.
azt_cli_check(help)
azt_cli_check(help_defaults)
azt_cli_check(unknown_command)
azt_cli_check(unknown_command_exit2)
azt_cli_check(unknown_option_exit2)

# azt inspect (issue 2, "Must show"); hand-edited field files.
azt_cli_check(inspect_csv_250hz)
azt_cli_check(inspect_binary_a)
azt_cli_check(inspect_binary_a_no_rate)
azt_cli_check(inspect_gsi16)
azt_cli_check(inspect_tps)
azt_cli_check(inspect_broken_csv)
azt_cli_check(inspect_usage_exit2)
azt_cli_check(inspect_missing_file_exit1)
azt_cli_check(inspect_campaign_unknown_key)
azt_cli_check(inspect_tps_decimal_comma)
azt_cli_check(inspect_kvh_tab_separated)

# azt process / azt montecarlo (issue 4), each on its own simulated copy of
# the level turning table.
azt_cli_check(process_ok)
azt_cli_check(process_reading_outside)
azt_cli_check(process_station_missing)
azt_cli_check(process_no_static_period)
azt_cli_check(process_alignment_too_short)
azt_cli_check(process_batch_no_static_period DEPENDS apps.process_no_static_period)
azt_cli_check(process_batch)
azt_cli_check(process_usage_exit2)
azt_cli_check(process_bad_method_exit2)
azt_cli_check(montecarlo_small)
azt_cli_check(montecarlo_batch LABELS long)

# azt allan (issue 3): the real KVH 1750 record, gaps, tau lists, bad input.
azt_test(apps allan_cli DEPS azt::io nlohmann_json::nlohmann_json)
target_compile_definitions(apps_allan_cli_test PRIVATE
  AZT_BINARY="$<TARGET_FILE:azt>")
add_dependencies(apps_allan_cli_test azt)

# azt simulate + azt allan on static_1h.yaml: ARW within 3 % (issue 3).
azt_test(apps static_1h DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(apps_static_1h_test PRIVATE
  AZT_BINARY="$<TARGET_FILE:azt>")
add_dependencies(apps_static_1h_test azt)

# azt plan vs a 500-run azt montecarlo of the batch method (issue 5).
azt_test(apps plan DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(apps_plan_test PRIVATE AZT_BINARY="$<TARGET_FILE:azt>")
add_dependencies(apps_plan_test azt)
set_tests_properties(apps.plan PROPERTIES LABELS long)

# The batch method on the tilt experiments, 100 Monte Carlo runs each.
azt_test(apps batch_montecarlo DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(apps_batch_montecarlo_test PRIVATE AZT_BINARY="$<TARGET_FILE:azt>")
add_dependencies(apps_batch_montecarlo_test azt)
set_tests_properties(apps.batch_montecarlo PROPERTIES LABELS long)

# azt process --out: report.txt, result.json, the covariance export (CSV,
# JSON, GNU Gama XML, JAG3D) parsed back against result.json; --units;
# nothing written on a non-zero exit (issue 6).
azt_test(apps process_export DEPS azt::estimator nlohmann_json::nlohmann_json)
target_compile_definitions(apps_process_export_test PRIVATE AZT_BINARY="$<TARGET_FILE:azt>")
add_dependencies(apps_process_export_test azt)

# The plots of process / allan / montecarlo --out (issue 6). The batch and
# Monte Carlo cases take ~10 s here but minutes each under ASan -O0: they
# run as apps.plots_cli_slow, in the normal build only.
set(AZT_PLOTS_SLOW
  "PlotsCli.GrossErrorFlaggedByBatchDataSnooping:PlotsCli.MonteCarloHistogramWithNormalCurves")
azt_test(apps plots_cli DEPS azt::io nlohmann_json::nlohmann_json)
target_compile_definitions(apps_plots_cli_test PRIVATE
  AZT_BINARY="$<TARGET_FILE:azt>")
add_dependencies(apps_plots_cli_test azt)
set_tests_properties(apps.plots_cli PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-${AZT_PLOTS_SLOW}")
add_test(NAME apps.plots_cli_slow COMMAND apps_plots_cli_test
  "--gtest_filter=${AZT_PLOTS_SLOW}")
set_tests_properties(apps.plots_cli_slow PROPERTIES LABELS long)

# azt calibrate (issue 5): the calibration campaign and a shaft campaign
# simulated once (calibrate_setup), the calibration file written once
# (calibrate), then used and broken by the others.
azt_cli_check(calibrate_setup FIXTURES_SETUP calib_files)
azt_cli_check(calibrate FIXTURES_REQUIRED calib_files FIXTURES_SETUP calib_file)
azt_cli_check(calibrate_process_batch FIXTURES_REQUIRED calib_files calib_file)
azt_cli_check(calibrate_process_euler FIXTURES_REQUIRED calib_files calib_file)
azt_cli_check(calibrate_bad_file FIXTURES_REQUIRED calib_files calib_file
  DEPENDS apps.calibrate_process_euler)
azt_cli_check(calibrate_bad_key FIXTURES_REQUIRED calib_files calib_file
  DEPENDS apps.calibrate_process_euler)
azt_cli_check(calibrate_no_known_station FIXTURES_REQUIRED calib_files)
azt_cli_check(calibrate_unobservable FIXTURES_REQUIRED calib_files)
azt_cli_check(calibrate_usage_exit2)
azt_cli_check(calibrate_null_delta FIXTURES_REQUIRED calib_files)

# report.html of azt process --out: self-contained, the report's order, the
# plots inline; rendered by headless chromium to an A4 PDF and a screenshot
# (skips where chromium is not installed).
azt_test(apps report_html)
target_compile_definitions(apps_report_html_test PRIVATE AZT_BINARY="$<TARGET_FILE:azt>")
add_dependencies(apps_report_html_test azt)

# The longest tests first (ctest starts them in descending COST, seconds
# measured on 2 cores).
set_tests_properties(apps.plan PROPERTIES COST 80)
set_tests_properties(apps.batch_montecarlo PROPERTIES COST 70)
