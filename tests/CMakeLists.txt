# Under the sanitizers the tests' own code (set-up, assertions, the gtest
# machinery) is compiled without optimisation: about a third less compile
# time of the test executables, while the libraries they test, where the
# run time is spent, keep the build's -O1.
if(AZT_SANITIZE)
  add_compile_options(-O0)
endif()

add_subdirectory(models)
add_subdirectory(io)
add_subdirectory(estimator)
add_subdirectory(apps)
add_subdirectory(sim)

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
