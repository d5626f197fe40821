# Under the sanitizers the tests' own code (set-up, assertions, the gtest
# machinery) is compiled without optimisation: about a third less compile
# time of the test executables, while the libraries they test, where the
# run time is spent, keep the build's -O1. The tests listed at the end keep
# -O1 too: their own code computes much.
if(AZT_SANITIZE)
  add_compile_options(-O0)
endif()

add_subdirectory(models)
add_subdirectory(io)
add_subdirectory(estimator)
add_subdirectory(apps)
add_subdirectory(sim)

# Tests whose own code does the heavy computing (synthetic logs and
# trajectories generated in the test, Eigen in loops): at -O0 their run
# time under the sanitizers grows by more than the compile time saved
# (measured on 2 cores: estimator.batch_problem 48 s -> 163 s,
# network_export 16 -> 48, sim.euler_oracle 17 -> 47, sim.trajectory
# 4 -> 29, estimator.transfer 4 -> 24, sim.simulator 15 -> 35,
# euler_integration 2 -> 16, batch_report 5 -> 16, motion_detection
# 1 -> 12; their compile time at -O0 is 114 s in all).
set(AZT_TESTS_AT_O1 estimator_batch_problem_test estimator_network_export_test
    sim_euler_oracle_test sim_trajectory_test estimator_transfer_test
    sim_simulator_test estimator_euler_integration_test
    estimator_batch_report_test estimator_motion_detection_test)
if(AZT_SANITIZE)
  foreach(target ${AZT_TESTS_AT_O1})
    target_compile_options(${target} PRIVATE -O1)
  endforeach()
endif()

# With AZT_TEST_PCH=ON every test executable reuses one precompiled header
# of what nearly all test sources parse (gtest and Eigen: about 2 s of
# compile per source, the sources themselves often less). GCC accepts a
# precompiled header only with the same code-generation options, so the
# -O1 tests above get their own; a header it cannot use is parsed as text.
function(azt_test_pch_target name)
  add_library(${name} STATIC ${CMAKE_CURRENT_SOURCE_DIR}/pch_anchor.cc)
  target_link_libraries(${name} PRIVATE GTest::gtest Eigen3::Eigen)
  target_precompile_headers(${name} PRIVATE
    <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
    <algorithm> <cmath> <cstdio> <cstdlib> <fstream> <map> <random>
    <sstream> <string> <vector>)
  set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL TRUE)
endfunction()

function(azt_reuse_test_pch dir pch pch_o1 o1_targets)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target ${targets})
    get_target_property(type ${target} TYPE)
    get_target_property(libs ${target} LINK_LIBRARIES)
    string(FIND "${libs}" "GTest::" uses_gtest)
    # Only the test executables: a tool such as make_test_files, built
    # without gtest's compile definitions, cannot use the header.
    if(type STREQUAL "EXECUTABLE" AND uses_gtest GREATER -1)
      if(target IN_LIST o1_targets)
        target_precompile_headers(${target} REUSE_FROM ${pch_o1})
      else()
        target_precompile_headers(${target} REUSE_FROM ${pch})
      endif()
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(subdir ${subdirs})
    azt_reuse_test_pch(${subdir} ${pch} ${pch_o1} "${o1_targets}")
  endforeach()
endfunction()

if(AZT_TEST_PCH)
  azt_test_pch_target(azt_test_pch)
  if(AZT_SANITIZE)
    azt_test_pch_target(azt_test_pch_o1)
    target_compile_options(azt_test_pch_o1 PRIVATE -O1)
    azt_reuse_test_pch(${CMAKE_CURRENT_SOURCE_DIR} azt_test_pch
                       azt_test_pch_o1 "${AZT_TESTS_AT_O1}")
  else()
    azt_reuse_test_pch(${CMAKE_CURRENT_SOURCE_DIR} azt_test_pch azt_test_pch
                       "")
  endif()
endif()

# With AZT_TESTS_IN_ALL=OFF every executable defined under tests/ is left
# out of `all` (scripts/test.sh builds the ones its ctest selection runs).
function(azt_exclude_tests_from_all dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target ${targets})
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "EXECUTABLE")
      set_target_properties(${target} PROPERTIES EXCLUDE_FROM_ALL TRUE)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(subdir ${subdirs})
    azt_exclude_tests_from_all(${subdir})
  endforeach()
endfunction()
if(NOT AZT_TESTS_IN_ALL)
  azt_exclude_tests_from_all(${CMAKE_CURRENT_SOURCE_DIR})
endif()
