azt_test(sim trajectory DEPS azt::sim)
azt_test(sim imu_errors DEPS azt::sim)
azt_test(sim mt19937_64 DEPS azt::sim)
azt_test(sim scenario DEPS azt::sim)
azt_test(sim simulator DEPS azt::sim)
azt_test(sim io_roundtrip DEPS azt::sim)
azt_test(sim euler_oracle DEPS azt::sim)
set_tests_properties(sim.euler_oracle PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-EulerOracleScenarios.*")
# The 1D error of every bundled scenario against the tilt-projection
# formula, noise free (one set each).
add_test(NAME sim.euler_oracle_scenarios COMMAND sim_euler_oracle_test
         --gtest_filter=EulerOracleScenarios.*)
azt_test(sim campaign_roundtrip DEPS azt::sim)

# The command line: azt simulate writes the files; bad input exits 1, a
# usage error 2.
set(sim_cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_vertical_shaft)
add_test(NAME sim.cli_simulate
  COMMAND sh -c "rm -rf '${sim_cli_out}' && $<TARGET_FILE:azt> simulate '${PROJECT_SOURCE_DIR}/examples/scenarios/vertical_shaft.yaml' --out '${sim_cli_out}' --sets 2 --seed 3 && for f in set01_imu.csv set01_tps.txt set02_imu.csv set02_tps.txt campaign.yaml truth.json; do test -s '${sim_cli_out}'/$f || exit 1; done && test ! -e '${sim_cli_out}'/set03_imu.csv && grep -q '\"seed\": 3' '${sim_cli_out}'/truth.json")
add_test(NAME sim.cli_simulate_bad_scenario_exit1
  COMMAND sh -c "printf 'name: x\\nrate_hz: abc\\n' > '${CMAKE_CURRENT_BINARY_DIR}/bad_scenario.yaml'; $<TARGET_FILE:azt> simulate '${CMAKE_CURRENT_BINARY_DIR}/bad_scenario.yaml' --out '${CMAKE_CURRENT_BINARY_DIR}/bad_out' 2> '${CMAKE_CURRENT_BINARY_DIR}/bad_err.txt'; test $? -eq 1 && grep -q 'bad_scenario.yaml:' '${CMAKE_CURRENT_BINARY_DIR}/bad_err.txt' && test ! -e '${CMAKE_CURRENT_BINARY_DIR}/bad_out/campaign.yaml'")
add_test(NAME sim.cli_simulate_no_out_exit2
  COMMAND sh -c "$<TARGET_FILE:azt> simulate '${PROJECT_SOURCE_DIR}/examples/scenarios/vertical_shaft.yaml'; test $? -eq 2")
azt_test(sim monte_carlo DEPS azt::sim)
# The paper's 20-run vertical shaft: minutes on 2 cores.
# Under ASan -O0 the Monte Carlo takes many minutes: normal build only
# (apps.montecarlo_small covers the same code under the sanitizers).
set_tests_properties(sim.monte_carlo PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-MonteCarloLong.*" LABELS long)
add_test(NAME sim.monte_carlo_long COMMAND sim_monte_carlo_test
         --gtest_filter=MonteCarloLong.*)
set_tests_properties(sim.monte_carlo_long PROPERTIES LABELS long)
# Gross errors in the readings: the scenario key and the random one (fast),
# and the 2 x 100-run data-snooping Monte Carlo of the 10-set vertical shaft
# (minutes: label long, normal build only).
azt_test(sim gross_error DEPS azt::sim)
set_tests_properties(sim.gross_error PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-GrossErrorMonteCarlo.*")
add_test(NAME sim.gross_error_montecarlo COMMAND sim_gross_error_test
         --gtest_filter=GrossErrorMonteCarlo.*)
set_tests_properties(sim.gross_error_montecarlo PROPERTIES LABELS long)
azt_test(sim field_campaign DEPS azt::sim)
# Field mistakes written by the scenario's mistakes: block, processed with
# every method (sim/mistakes.h, estimator/plausibility.h), and clean runs of
# every bundled scenario without a plausibility finding.
azt_test(sim mistakes DEPS azt::sim azt::estimator)
set(sim_mistake_out ${CMAKE_CURRENT_BINARY_DIR}/cli_mistake_face2)
add_test(NAME sim.cli_mistake_face_two_exit1
  COMMAND sh -c "rm -rf '${sim_mistake_out}' && mkdir -p '${sim_mistake_out}' && { cat '${PROJECT_SOURCE_DIR}/examples/scenarios/vertical_shaft.yaml'; printf 'mistakes: {face_two_unreduced: true}\\n'; } > '${sim_mistake_out}/scenario.yaml' && $<TARGET_FILE:azt> simulate '${sim_mistake_out}/scenario.yaml' --out '${sim_mistake_out}' --sets 1 --seed 5 > /dev/null && $<TARGET_FILE:azt> process '${sim_mistake_out}/campaign.yaml' --method euler3d > '${sim_mistake_out}/out.txt' 2>&1; test $? -eq 1 && grep -q 'set01_tps.txt:[0-9]*:.*face-II reading not reduced' '${sim_mistake_out}/out.txt'")
# Reference target vs network (estimator/plausibility.h CheckReferenceTargets)
# through the files, both ways: BOTTOM (true 112.87654 gon) with Hz 50 to P12
# and the network azimuth 162.87654 gon is quiet; 10 mgon off warns at the
# reference's line.
set(sim_reference_out ${CMAKE_CURRENT_BINARY_DIR}/cli_reference_target)
add_test(NAME sim.cli_reference_target_vs_network
  COMMAND sh -c "rm -rf '${sim_reference_out}' && $<TARGET_FILE:azt> simulate '${PROJECT_SOURCE_DIR}/examples/scenarios/vertical_shaft.yaml' --out '${sim_reference_out}' --sets 2 --seed 3 > /dev/null && cd '${sim_reference_out}' && sed 's/  BOTTOM: {}/  BOTTOM: {reference: {target: P12, hz_gon: 50.0, azimuth_gon: 162.87654, azimuth_sigma_mgon: 0.3}}/' campaign.yaml > good.yaml && sed 's/  BOTTOM: {}/  BOTTOM: {reference: {target: P12, hz_gon: 50.0, azimuth_gon: 162.88654, azimuth_sigma_mgon: 0.3}}/' campaign.yaml > bad.yaml && $<TARGET_FILE:azt> process good.yaml --method euler3d > good.txt 2>&1 && ! grep -q 'network gives' good.txt && $<TARGET_FILE:azt> process bad.yaml --method euler3d > bad.txt 2>&1 && grep -q 'bad.yaml:17] station BOTTOM: .*network gives 162.88654 gon' bad.txt")
# Issue 10 (rests): the settling shaft (batch) and the trolley (all methods).
azt_test(sim rests_montecarlo DEPS azt::sim)
set_tests_properties(sim.rests_montecarlo PROPERTIES LABELS long)

# The longest tests first (ctest starts them in descending COST, seconds
# measured on 2 cores), so that they run beside the short ones instead of
# alone at the end.
set_tests_properties(sim.gross_error_montecarlo PROPERTIES COST 150)
set_tests_properties(sim.monte_carlo_long PROPERTIES COST 50)
set_tests_properties(sim.mistakes PROPERTIES COST 40)
# sim/planner.h: closed-form cases and a small Monte Carlo of the batch
# method (AZT_MC_RUNS for more runs).
azt_test(sim planner DEPS azt::sim azt::estimator)
