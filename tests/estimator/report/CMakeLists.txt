azt_test(estimator process_report DEPS azt::estimator)
azt_test(estimator batch_report DEPS azt::estimator)
azt_test(estimator network_export DEPS azt::estimator)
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
  # The longest test first (ctest starts tests in descending COST, seconds
  # measured on 2 cores).
  set_tests_properties(third_party.gama_local_build PROPERTIES COST 250)
endif()
