# The command line is tested too: exit codes and output of azt itself.
add_test(NAME apps.help COMMAND azt --help)
# Option defaults as the shortest text that reads back (0.05, not
# 0.050000000000000003).
add_test(NAME apps.help_defaults COMMAND sh -c "$<TARGET_FILE:azt> help process | grep -q \"velocity_threshold_m_s (double, default '0.05')\" && ! $<TARGET_FILE:azt> help process | grep -q '00000000'")
set_tests_properties(apps.help PROPERTIES PASS_REGULAR_EXPRESSION "commands:")
add_test(NAME apps.unknown_command COMMAND azt frobnicate)
set_tests_properties(apps.unknown_command PROPERTIES WILL_FAIL TRUE)
add_test(NAME apps.unknown_command_exit2 COMMAND sh -c "$<TARGET_FILE:azt> frobnicate; test $? -eq 2")
add_test(NAME apps.unknown_option_exit2 COMMAND sh -c "$<TARGET_FILE:azt> version --bogus; test $? -eq 2")

# azt inspect (issue 2, "Must show"). Tests with a PASS_REGULAR_EXPRESSION
# ignore the exit code, so their shell checks print AZT_CHECK_FAILED (a
# FAIL_REGULAR_EXPRESSION) when one fails. make_test_files writes the inputs into
# a scratch folder of the build tree.
add_executable(make_test_files make_test_files.cc)
target_link_libraries(make_test_files PRIVATE azt::io)
set(AZT_INSPECT_DIR "${CMAKE_CURRENT_BINARY_DIR}/inspect")
file(MAKE_DIRECTORY "${AZT_INSPECT_DIR}")
set(MK "$<TARGET_FILE:make_test_files>")
set(AZT "$<TARGET_FILE:azt>")
set(D "${AZT_INSPECT_DIR}")

# 250 Hz, 270 s canonical CSV: 67 501 samples, 250 Hz, 270 s; JSON keys.
add_test(NAME apps.inspect_csv_250hz COMMAND sh -c
  "( ${MK} csv_250hz_270s ${D}/log.csv && rm -f ${D}/log.json && ${AZT} inspect ${D}/log.csv --json ${D}/log.json && grep -q '\"samples\": 67501' ${D}/log.json && grep -q '\"rate_hz\": 250.0' ${D}/log.json && grep -q '\"duration_s\": 270.0' ${D}/log.json && grep -q '\"static_periods_detected\": true' ${D}/log.json ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.inspect_csv_250hz PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "samples: +67501.*rate: +250\\.000 Hz measured, 250\\.000 Hz nominal.*duration: +270\\.000 s.*mean rate: +x 2\\.063  y -4\\.125  z 6\\.188 deg/h.*static periods: +1\n +0\\.000 \\.\\. 270\\.000 s")

# 100 format-A messages, one CRC flipped, one missing: 98 samples, 1 CRC
# error, 2 sequence gaps, 2 missing samples.
add_test(NAME apps.inspect_binary_a COMMAND sh -c
  "( ${MK} bin_a_100 ${D}/log.bin && ${AZT} inspect ${D}/log.bin --rate_hz 1000 --json ${D}/bin.json && grep -q '\"crc_errors\": 1' ${D}/bin.json && grep -q '\"missing_samples\": 2' ${D}/bin.json && grep -q '\"sequence_gaps\": 2' ${D}/bin.json && grep -q '\"samples\": 98' ${D}/bin.json ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.inspect_binary_a PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "samples: +98\n.*sequence gaps: +2 \\(2 missing samples\\).*CRC errors: +1\n")
# Without a rate the messages are still counted (times unknown).
add_test(NAME apps.inspect_binary_a_no_rate COMMAND sh -c "( ${MK} bin_a_100 ${D}/log2.bin && ${AZT} inspect ${D}/log2.bin ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.inspect_binary_a_no_rate PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "samples: +98\n.*rate: +unknown Hz measured")

add_test(NAME apps.inspect_gsi16 COMMAND sh -c
  "( ${MK} gsi16 ${D}/top.gsi && ${AZT} inspect ${D}/top.gsi --json ${D}/gsi.json && grep -q '\"readings\": 3' ${D}/gsi.json && grep -q '\"kind\": \"tps\"' ${D}/gsi.json ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.inspect_gsi16 PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "Leica GSI-16.*readings: +3\n.*top: 3 readings \\(face I 2, face II 1\\), t = 36000\\.00 \\.\\. 36120\\.00 s")

add_test(NAME apps.inspect_tps COMMAND sh -c
  "( ${MK} tps ${D}/tps.txt && ${AZT} inspect ${D}/tps.txt --json ${D}/tps.json && grep -q '\"readings\": 5' ${D}/tps.json && tr -d ' \\n' < ${D}/tps.json | grep -q '\"stations\":\\[\"TOP\",\"BOTTOM\"\\]' ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.inspect_tps PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "readings: +5\n.*TOP: 2 readings \\(face I 1, face II 1\\).*BOTTOM: 3 readings \\(face I 2, face II 1\\)")

# A broken row at line 2001: exit 1, the message names file and line, and
# no JSON is left behind.
add_test(NAME apps.inspect_broken_csv COMMAND sh -c
  "( ${MK} csv_broken_2001 ${D}/broken.csv && rm -f ${D}/broken.json; ${AZT} inspect ${D}/broken.csv --json ${D}/broken.json; rc=$?; test $rc -eq 1 && test ! -e ${D}/broken.json && ! ls ${D} | grep -q broken.json ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.inspect_broken_csv PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "broken\\.csv:2001:[0-9]+: Gyro X \\(deg/s\\): a number expected, got 'abc'")

add_test(NAME apps.inspect_usage_exit2 COMMAND sh -c "${AZT} inspect; test $? -eq 2")
add_test(NAME apps.inspect_missing_file_exit1 COMMAND sh -c "${AZT} inspect ${D}/does-not-exist.csv; test $? -eq 1")

# A campaign file is validated: an unknown key is bad input naming its line.
add_test(NAME apps.inspect_campaign_unknown_key COMMAND sh -c
  "( printf 'name: x\\nstations: {A: {}}\\nsets: []\\nbogus: 1\\n' > ${D}/c.yaml; ${AZT} inspect ${D}/c.yaml; test $? -eq 1 ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.inspect_campaign_unknown_key PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED
  PASS_REGULAR_EXPRESSION "c\\.yaml:4:1: unknown key 'bogus' in the campaign; valid keys: name, site")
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

# azt process / azt montecarlo (issue 4): on files written by azt simulate.
# Each test simulates its own copy of the level turning table (2 sets), so
# that the tests can run in parallel.
set(AZT_PROCESS_DIR "${CMAKE_CURRENT_BINARY_DIR}/process")
file(MAKE_DIRECTORY "${AZT_PROCESS_DIR}")
set(P "${AZT_PROCESS_DIR}")
set(TT "${PROJECT_SOURCE_DIR}/examples/scenarios/turning_table_level.yaml")

add_test(NAME apps.process_ok COMMAND sh -c
  "( rm -rf ${P}/ok && ${AZT} simulate ${TT} --out ${P}/ok --sets 2 >/dev/null && ${AZT} process ${P}/ok/campaign.yaml --method euler1d --json ${P}/ok/p.json --out ${P}/ok/out && grep -q '\"method\": \"euler1d\"' ${P}/ok/p.json && grep -q '\"orientation_offset_gon\"' ${P}/ok/p.json && grep -q '\"sigma_mgon\"' ${P}/ok/p.json && test -s ${P}/ok/out/result.json && test -s ${P}/ok/out/report.txt && test ! -e ${P}/ok/out/covariance.csv && test -s ${P}/ok/out/heading.dat ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.process_ok PROPERTIES FAIL_REGULAR_EXPRESSION "AZT_CHECK_FAILED;FAILED" PASS_REGULAR_EXPRESSION
  "== summary ==.*TS: 251\\.23456 gon \\(fixed datum\\).*TS2: .* mgon.*transfers per direction.*== details per set ==.*set set01: .*TS -> TS2 .*offset .*set set02: ")

# A reading moved into the turn: set01 fails naming the TPS file and line,
# set02 is still processed, exit 1.
add_test(NAME apps.process_reading_outside COMMAND sh -c
  "( rm -rf ${P}/out1 && ${AZT} simulate ${TT} --out ${P}/out1 --sets 2 >/dev/null && sed -i '3s/^\\(TS *\\)[0-9.]*/\\1140.000/' ${P}/out1/set01_tps.txt && ${AZT} process ${P}/out1/campaign.yaml; test $? -eq 1 ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.process_reading_outside PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "FAILED sets: set01.*set set01: FAILED\n  [^\n]*set01_tps\\.txt:3: reading of station TS at t = 140\\.000 s[^\n]*outside every static period.*set set02: [0-9]+ samples.*TS -> TS2")

add_test(NAME apps.process_station_missing COMMAND sh -c
  "( rm -rf ${P}/miss && ${AZT} simulate ${TT} --out ${P}/miss --sets 2 >/dev/null && sed -i 's/^TS2 /TSX /' ${P}/miss/set02_tps.txt && ${AZT} process ${P}/miss/campaign.yaml; test $? -eq 1 ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.process_station_missing PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "station 'TSX' of [^\n]*set02_tps\\.txt:[0-9]+ is not listed under 'stations'")

add_test(NAME apps.process_no_static_period COMMAND sh -c
  "( rm -rf ${P}/nost && ${AZT} simulate ${TT} --out ${P}/nost --sets 1 >/dev/null && ${AZT} process ${P}/nost/campaign.yaml --min_static_s 1000; test $? -eq 1 ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.process_no_static_period PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "set01_imu\\.csv: set set01: no static period found")

add_test(NAME apps.process_alignment_too_short COMMAND sh -c
  "( rm -rf ${P}/short && ${AZT} simulate ${TT} --out ${P}/short --sets 1 >/dev/null && ${AZT} process ${P}/short/campaign.yaml --method euler3d --min_alignment_s 200; test $? -eq 1 ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.process_alignment_too_short PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "set01_imu\\.csv: set set01: the first static period .* too short for the alignment \\(expected at least 200")

# The batch path refuses a set without static periods in the same words.
add_test(NAME apps.process_batch_no_static_period COMMAND sh -c
  "( ${AZT} process ${P}/nost/campaign.yaml --method batch --min_static_s 1000; test $? -eq 1 ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.process_batch_no_static_period PROPERTIES
  DEPENDS apps.process_no_static_period FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED
  PASS_REGULAR_EXPRESSION "set01_imu\\.csv: set set01: no static period found")

# --method batch: the joint adjustment with its docs/results.md keys.
add_test(NAME apps.process_batch COMMAND sh -c
  "( rm -rf ${P}/batch && ${AZT} simulate ${TT} --out ${P}/batch --sets 2 >/dev/null && ${AZT} process ${P}/batch/campaign.yaml --method batch --json ${P}/batch/p.json && grep -q '\"method\": \"batch\"' ${P}/batch/p.json && grep -q '\"variance_factor\"' ${P}/batch/p.json && grep -q '\"global_test\"' ${P}/batch/p.json && grep -q '\"outliers\"' ${P}/batch/p.json && grep -q '\"covariance\"' ${P}/batch/p.json && grep -q '\"orientation_offset_gon\"' ${P}/batch/p.json ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.process_batch PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "joint adjustment \\(batch\\).*global test")

add_test(NAME apps.process_usage_exit2 COMMAND sh -c "${AZT} process; test $? -eq 2")
add_test(NAME apps.process_bad_method_exit2 COMMAND sh -c "${AZT} process x.yaml --method kalman; test $? -eq 2")

add_test(NAME apps.montecarlo_small COMMAND sh -c
  "( rm -f ${P}/mc.json && ${AZT} montecarlo ${TT} --runs 2 --sets 1 --threads 2 --seed 5 --json ${P}/mc.json && grep -q '\"runs\": 2' ${P}/mc.json && grep -q '\"error_mgon\"' ${P}/mc.json && grep -q '\"by_transfer\"' ${P}/mc.json && grep -q '\"euler1d\"' ${P}/mc.json ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.montecarlo_small PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "2 runs, seeds 5\\.\\.6.*euler1d +pooled: n 2.*TS -> TS2: n 2.*euler3d")
add_test(NAME apps.montecarlo_batch COMMAND sh -c
  "( ${AZT} montecarlo ${TT} --runs 2 --methods batch,euler1d --json ${P}/mc_batch.json >/dev/null && grep -q '\"predicted_sigma_mgon\"' ${P}/mc_batch.json ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.montecarlo_batch PROPERTIES FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED
  LABELS long)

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

# azt calibrate (issue 5): on the simulated calibration campaign, a shaft
# campaign processed with the calibration file, bad calibration files,
# campaigns that cannot calibrate.
set(AZT_CALIB_DIR "${CMAKE_CURRENT_BINARY_DIR}/calibrate")
file(MAKE_DIRECTORY "${AZT_CALIB_DIR}")
set(C "${AZT_CALIB_DIR}")
set(CALSCN "${PROJECT_SOURCE_DIR}/examples/scenarios/calibration.yaml")
set(SHAFT "${PROJECT_SOURCE_DIR}/examples/scenarios/vertical_shaft.yaml")
add_test(NAME apps.calibrate_setup COMMAND sh -c
  "( rm -rf ${C}/cal ${C}/shaft && ${AZT} simulate ${CALSCN} --out ${C}/cal >/dev/null && ${AZT} simulate ${SHAFT} --out ${C}/shaft --sets 2 --seed 4 >/dev/null ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.calibrate_setup PROPERTIES FIXTURES_SETUP calib_files
  FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED)
add_test(NAME apps.calibrate COMMAND sh -c
  "( rm -f ${C}/cal/calib.yaml ${C}/cal/cal.json && ${AZT} calibrate ${C}/cal/campaign.yaml --out ${C}/cal/ --json ${C}/cal/cal.json --imu_id KVH-4711 && grep -q '^format: azt-calibration/1' ${C}/cal/calib.yaml && grep -q 'KVH-4711' ${C}/cal/calib.yaml && grep -q 'azt_version: \"0.1.0\"' ${C}/cal/calib.yaml && grep -q '\"imu_to_gap1_offset_sigma_mgon\"' ${C}/cal/cal.json && grep -q '\"gyro_scale_sigma_ppm\"' ${C}/cal/cal.json && grep -q '\"correlation\"' ${C}/cal/cal.json ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.calibrate PROPERTIES FIXTURES_REQUIRED calib_files
  FIXTURES_SETUP calib_file FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED
  PASS_REGULAR_EXPRESSION
  "delta +\\(IMU-to-GAP1 offset\\) +100\\.[0-9]+ gon +sigma.*epsilon \\(edge tilt\\) +[0-9.-]+ mgon +sigma.*gyro scale x +[0-9.-]+ ppm.*gyro scale z +[0-9.-]+ ppm.*correlation matrix:.*calibration written to")
# The shaft campaign with `calibration:` instead of the offset (epsilon
# 'estimate': the file's value as prior): batch and euler3d use it.
add_test(NAME apps.calibrate_process_batch COMMAND sh -c
  "( cp ${C}/cal/calib.yaml ${C}/shaft/calib.yaml && sed -e 's/^imu_to_gap1_offset_gon:.*/calibration: calib.yaml/' -e 's/^imu_to_gap1_tilt_mgon:.*/imu_to_gap1_tilt_mgon: estimate/' ${C}/shaft/campaign.yaml > ${C}/shaft/with_calib.yaml && ${AZT} process ${C}/shaft/with_calib.yaml --method batch --json ${C}/shaft/p.json && grep -q 'calibration used' ${C}/shaft/p.json ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.calibrate_process_batch PROPERTIES FIXTURES_REQUIRED "calib_files;calib_file"
  FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "calibration used: +delta 100\\.[0-9]+ gon \\+- [0-9.]+ mgon, epsilon [0-9.-]+ \\+- [0-9.]+ mgon, scale x")
add_test(NAME apps.calibrate_process_euler COMMAND sh -c
  "( cp ${C}/cal/calib.yaml ${C}/shaft/calib.yaml && sed -e 's/^imu_to_gap1_offset_gon:.*/calibration: calib.yaml/' ${C}/shaft/campaign.yaml > ${C}/shaft/with_calib2.yaml && ${AZT} process ${C}/shaft/with_calib2.yaml --method euler3d ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.calibrate_process_euler PROPERTIES FIXTURES_REQUIRED "calib_files;calib_file"
  FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "calibration epsilon: +not used: the campaign's imu_to_gap1_tilt_mgon 0\\.000 mgon takes precedence.*calibration used: +delta 100\\.")
# Bad calibration files: exit 1 naming file and line.
add_test(NAME apps.calibrate_bad_file COMMAND sh -c
  "( sed -e 's/^format:.*/format: azt-calibration\\/0/' ${C}/cal/calib.yaml > ${C}/shaft/bad1.yaml && sed -e 's/^calibration:.*/calibration: bad1.yaml/' ${C}/shaft/with_calib2.yaml > ${C}/shaft/bad1_campaign.yaml && ${AZT} process ${C}/shaft/bad1_campaign.yaml; test $? -eq 1 ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.calibrate_bad_file PROPERTIES FIXTURES_REQUIRED "calib_files;calib_file"
  DEPENDS apps.calibrate_process_euler
  FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "bad1\\.yaml:[0-9]+:[0-9]+: format: 'azt-calibration/1' expected")
add_test(NAME apps.calibrate_bad_key COMMAND sh -c
  "( cp ${C}/cal/calib.yaml ${C}/shaft/bad2.yaml && echo 'delta_gon: 100' >> ${C}/shaft/bad2.yaml && sed -e 's/^calibration:.*/calibration: bad2.yaml/' ${C}/shaft/with_calib2.yaml > ${C}/shaft/bad2_campaign.yaml && ${AZT} process ${C}/shaft/bad2_campaign.yaml; test $? -eq 1 ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.calibrate_bad_key PROPERTIES FIXTURES_REQUIRED "calib_files;calib_file"
  DEPENDS apps.calibrate_process_euler
  FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "bad2\\.yaml:[0-9]+:1: unknown key 'delta_gon' in the calibration file")
# No known station: a clear refusal, no file written.
add_test(NAME apps.calibrate_no_known_station COMMAND sh -c
  "( sed -e 's/^  TS: .*/  TS: {}/' ${C}/cal/campaign.yaml > ${C}/cal/unknown.yaml && rm -f ${C}/cal/none.yaml && ${AZT} calibrate ${C}/cal/unknown.yaml --out ${C}/cal/none.yaml; test $? -eq 1 && test ! -e ${C}/cal/none.yaml ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.calibrate_no_known_station PROPERTIES FIXTURES_REQUIRED calib_files
  FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "needs at least one station with a known orientation")
# A shaft campaign cannot calibrate epsilon or the scale factors: the notes
# say which pose or rotation is missing.
add_test(NAME apps.calibrate_unobservable COMMAND sh -c
  "( ${AZT} calibrate ${C}/shaft/campaign.yaml --out ${C}/shaft/shaft_calib.yaml && grep -q 'gyro_scale_ppm: \\[null, null, null\\]' ${C}/shaft/shaft_calib.yaml && grep -q '^imu_to_gap1_tilt_mgon: null' ${C}/shaft/shaft_calib.yaml ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.calibrate_unobservable PROPERTIES FIXTURES_REQUIRED calib_files
  FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "note: gyro scale x not determined, fixed at 0 ppm: the largest rotation about the IMU x axis.*note: epsilon not [^\n]*tilted by at most")
add_test(NAME apps.calibrate_usage_exit2 COMMAND sh -c "${AZT} calibrate x.yaml; test $? -eq 2")
# A calibration file with only scale z (delta null): without
# imu_to_gap1_offset_gon in the campaign that is an error naming the
# campaign's calibration line; with the offset given, the scale prior is
# used and the campaign's delta kept.
add_test(NAME apps.calibrate_null_delta COMMAND sh -c
  "( printf 'format: azt-calibration/1\\nimu_to_gap1_offset_gon: null\\nimu_to_gap1_tilt_mgon: null\\ngyro_scale_ppm: [null, null, 20]\\ngyro_scale_sigma_ppm: [null, null, 2]\\ncovariance:\\n  parameters: [gyro_scale_z]\\n  units: [ppm]\\n  matrix:\\n    - [4]\\n' > ${C}/shaft/onlyz.yaml && sed -e 's/^imu_to_gap1_offset_gon:.*/calibration: onlyz.yaml/' ${C}/shaft/campaign.yaml > ${C}/shaft/onlyz_campaign.yaml && ${AZT} process ${C}/shaft/onlyz_campaign.yaml --method batch; test $? -eq 1 && sed -e 's/^imu_to_gap1_tilt_mgon:.*/calibration: onlyz.yaml/' ${C}/shaft/campaign.yaml > ${C}/shaft/onlyz2_campaign.yaml && ${AZT} process ${C}/shaft/onlyz2_campaign.yaml --method batch ) || echo AZT_CHECK_FAILED")
set_tests_properties(apps.calibrate_null_delta PROPERTIES FIXTURES_REQUIRED calib_files
  FAIL_REGULAR_EXPRESSION AZT_CHECK_FAILED PASS_REGULAR_EXPRESSION
  "onlyz_campaign\\.yaml:[0-9]+: imu_to_gap1_offset_gon is not given and the calibration file [^\n]*onlyz\\.yaml has no delta.*calibration used: +scale z 20\\.00 \\+- 2\\.00 ppm")

# report.html of azt process --out: self-contained, the report's order, the
# plots inline; rendered by headless chromium to an A4 PDF and a screenshot
# (skips where chromium is not installed).
azt_test(apps report_html)
target_compile_definitions(apps_report_html_test PRIVATE AZT_BINARY="$<TARGET_FILE:azt>")
add_dependencies(apps_report_html_test azt)

# Hand-edited field files: the reader of the kind they are meant as names
# the line (not "not a file azt knows"); tab-separated KVH CSV is read.
set(FIELD_DIR "${CMAKE_CURRENT_BINARY_DIR}/field")
file(MAKE_DIRECTORY "${FIELD_DIR}")
add_test(NAME apps.inspect_tps_decimal_comma COMMAND sh -c
  "printf 'TOP 30.00 62.56120 100.0012 1\\nTOP 35.20 62,56123 100.0012 1\\n' > ${FIELD_DIR}/dc.txt; $<TARGET_FILE:azt> inspect ${FIELD_DIR}/dc.txt 2> ${FIELD_DIR}/dc.err; test $? -eq 1 && grep -q 'dc.txt:2:11: hz_gon: a number expected.*a decimal comma' ${FIELD_DIR}/dc.err")
add_test(NAME apps.inspect_kvh_tab_separated COMMAND sh -c
  "printf 'Data rate (Hz): 100\\nTime (s)\\tGyro X (deg/s)\\tGyro Y (deg/s)\\tGyro Z (deg/s)\\tAccel X (g)\\tAccel Y (g)\\tAccel Z (g)\\n0.00\\t0\\t0\\t0\\t0\\t0\\t1\\n0.01\\t0\\t0\\t0\\t0\\t0\\t1\\n0.02\\t0\\t0' > ${FIELD_DIR}/tab.csv; $<TARGET_FILE:azt> inspect ${FIELD_DIR}/tab.csv > ${FIELD_DIR}/tab.out 2>&1 && grep -q 'samples: *2' ${FIELD_DIR}/tab.out && grep -q 'tab.csv:5' ${FIELD_DIR}/tab.out")

# The longest tests first (ctest starts them in descending COST, seconds
# measured on 2 cores).
set_tests_properties(apps.plan PROPERTIES COST 80)
set_tests_properties(apps.batch_montecarlo PROPERTIES COST 70)
