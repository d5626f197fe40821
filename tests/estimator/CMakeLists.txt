azt_test(estimator chi_square DEPS azt::estimator)
azt_test(estimator fft DEPS azt::estimator)
azt_test(estimator psd DEPS azt::estimator)
azt_test(estimator allan DEPS azt::estimator)
azt_test(estimator preprocess DEPS azt::estimator)
azt_test(estimator motion_detection DEPS azt::estimator)
azt_test(estimator alignment DEPS azt::estimator)
azt_test(estimator euler_integration DEPS azt::estimator)
azt_test(estimator transfer DEPS azt::estimator)
azt_test(estimator process_report DEPS azt::estimator)
azt_test(estimator batch_factors DEPS azt::estimator)
azt_test(estimator batch_statistics DEPS azt::estimator)
azt_test(estimator batch_problem DEPS azt::estimator)
# NormalMatrixCovariance against ceres::Covariance, the rank check both ways.
azt_test(estimator batch_covariance DEPS azt::estimator)
azt_test(estimator batch_montecarlo DEPS azt::estimator)
# 60 Monte Carlo runs of the synthetic set: seconds here, minutes under ASan.
set_tests_properties(estimator.batch_montecarlo PROPERTIES LABELS long)
azt_test(estimator batch_report DEPS azt::estimator)
azt_test(estimator batch_heading_change DEPS azt::estimator azt::sim)
# The simulator as oracle (tests may link sim; the estimator library may not).
azt_test(estimator batch_sim_oracle DEPS azt::estimator azt::sim)
set_tests_properties(estimator.batch_sim_oracle PROPERTIES LABELS long)
azt_test(estimator network_export DEPS azt::estimator)
# azt calibrate against the simulator (calibration.yaml): 3 seeds within
# 3 sigma, observability messages, the prior factor, a shaft with a prior.
azt_test(estimator calibration_sim DEPS azt::estimator azt::sim)
set_tests_properties(estimator.calibration_sim PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-CalibrationEnsemble.*")
# 30-run ensemble: empirical SD vs reported sigma.
add_test(NAME estimator.calibration_ensemble COMMAND estimator_calibration_sim_test
         --gtest_filter=CalibrationEnsemble.*)
set_tests_properties(estimator.calibration_ensemble PROPERTIES LABELS long)
# Gauss-Markov bias drift and transport rate (issue 5, "The model").
azt_test(estimator batch_drift DEPS azt::estimator)
azt_test(estimator batch_drift_oracle DEPS azt::estimator azt::sim)
# The noise-free checks run everywhere; the Monte Carlo runs (minutes) in
# the normal build only, labelled long.
set_tests_properties(estimator.batch_drift_oracle PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-*Long.*")
add_test(NAME estimator.batch_drift_oracle_long
         COMMAND estimator_batch_drift_oracle_test --gtest_filter=*Long.*)
set_tests_properties(estimator.batch_drift_oracle_long PROPERTIES LABELS long)
# Plausibility checks of the inputs (estimator/plausibility.h), both ways.
azt_test(estimator plausibility DEPS azt::estimator)
# Model tests that act (issue 11): group tests, snooping stop rule, the
# Euler transfer w-tests, and the issue's three cases on the simulator.
azt_test(estimator model_tests DEPS azt::estimator azt::sim)
set_tests_properties(estimator.model_tests PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-ModelTestsLong.*")
add_test(NAME estimator.model_tests_long COMMAND estimator_model_tests_test
         --gtest_filter=ModelTestsLong.*)
set_tests_properties(estimator.model_tests_long PROPERTIES LABELS long)
# Rest detection on the bundled scenarios and on a settling platform
# (simulator as oracle), and the hand-given interval check.
azt_test(estimator rest_detection_sim DEPS azt::estimator azt::sim)
# The real network-adjustment client (issue 15): GNU Gama's gama-local,
# built once per build tree from ../shared/third_party (a fixture test,
# 2-4 min on 2 idle cores, measured 10 min wall / 1 min 52 s CPU on a
# machine at load 12 - hence the timeout; in parallel with the other
# tests; it says so and the gama-local tests skip where the sources are
# absent). Normal build only:
# gama-local is a test tool, not azt code to sanitize.
if(NOT AZT_SANITIZE)
  set(AZT_GAMA_DIR ${CMAKE_BINARY_DIR}/third_party/gama)
  add_test(NAME third_party.gama_local_build
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/build-gama-local.sh
                   ${PROJECT_SOURCE_DIR}/../shared/third_party/gnu-gama-2.03.tar.gz
                   ${AZT_GAMA_DIR})
  set_tests_properties(third_party.gama_local_build PROPERTIES
    FIXTURES_SETUP gama_local TIMEOUT 1800 LABELS gama)
  azt_test(estimator gama_local DEPS azt::estimator)
  set_tests_properties(estimator.gama_local PROPERTIES
    FIXTURES_REQUIRED gama_local LABELS gama
    ENVIRONMENT "AZT_GAMA_LOCAL=${AZT_GAMA_DIR}/gama-local")
endif()
# Declared frames (issue 15): convergence, Laplace, the tunnel portal with
# a grid datum; the Monte Carlo (AZT_FRAME_MC_RUNS, default 10) is long.
azt_test(estimator frame DEPS azt::estimator azt::sim)
set_tests_properties(estimator.frame PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-FrameLong.*")
add_test(NAME estimator.frame_long COMMAND estimator_frame_test
         --gtest_filter=FrameLong.*)
set_tests_properties(estimator.frame_long PROPERTIES LABELS long)
# The batch's knot chain: turning rest edges moved into the ride, readings
# in them tied to their own epoch (docs/rests.md).
azt_test(estimator knot_chain DEPS azt::estimator azt::sim)

# The longest tests first (ctest starts them in descending COST, seconds
# measured on 2 cores): the gama-local build as early as possible.
if(NOT AZT_SANITIZE)
  set_tests_properties(third_party.gama_local_build PROPERTIES COST 250)
endif()
set_tests_properties(estimator.batch_drift_oracle_long PROPERTIES COST 90)
set_tests_properties(estimator.calibration_ensemble PROPERTIES COST 60)
