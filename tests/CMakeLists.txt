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
if(AZT_SANITIZE)
  foreach(target estimator_batch_problem_test estimator_network_export_test
                 sim_euler_oracle_test sim_trajectory_test
                 estimator_transfer_test sim_simulator_test
                 estimator_euler_integration_test estimator_batch_report_test
                 estimator_motion_detection_test)
    target_compile_options(${target} PRIVATE -O1)
  endforeach()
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
