# Prints the names of the executables (CMake targets) that the tests of a
# ctest selection run, one per line, so that a build tree configured with
# AZT_TESTS_IN_ALL=OFF builds only those:
#   cmake -DBUILD_DIR=build "-DSELECT=-L;long" -P scripts/test-targets.cmake
# SELECT is a list of ctest selection arguments (-L, -LE, -R, ...). ctest
# picks the tests (labels and fixtures as when it runs them); the programs
# come from the build tree's CTestTestfile.cmake files, read here with
# add_test and subdirs redefined. Tests that run a program outside the
# build tree (sh, bash) need no target of their own: what they call (azt)
# is part of `all`.
if(NOT DEFINED BUILD_DIR)
  message(FATAL_ERROR "test-targets.cmake: set -DBUILD_DIR=<build tree>")
endif()
get_filename_component(build_dir "${BUILD_DIR}" ABSOLUTE)

# Test name -> program, from the generated test files.
function(add_test name program)
  set_property(GLOBAL PROPERTY "azt_program_${name}" "${program}")
endfunction()
function(set_tests_properties)
endfunction()
macro(subdirs dir)
  azt_read_testfile("${CMAKE_CURRENT_LIST_DIR}/${dir}")
endmacro()
function(azt_read_testfile dir)
  if(EXISTS "${dir}/CTestTestfile.cmake")
    include("${dir}/CTestTestfile.cmake")
  endif()
endfunction()
azt_read_testfile("${build_dir}")

execute_process(COMMAND ctest --show-only=json-v1 ${SELECT}
                WORKING_DIRECTORY "${build_dir}"
                OUTPUT_VARIABLE json RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "test-targets.cmake: ctest --show-only failed in ${build_dir}")
endif()
string(JSON count LENGTH "${json}" tests)
set(targets "")
if(count GREATER 0)
  math(EXPR last "${count} - 1")
  foreach(i RANGE ${last})
    string(JSON name GET "${json}" tests ${i} name)
    get_property(program GLOBAL PROPERTY "azt_program_${name}")
    if(program STREQUAL "")
      message(FATAL_ERROR "test-targets.cmake: no program found for test ${name}")
    endif()
    string(FIND "${program}" "${build_dir}/" at)
    if(at EQUAL 0)
      get_filename_component(target "${program}" NAME)
      list(APPEND targets "${target}")
    endif()
  endforeach()
endif()
list(REMOVE_DUPLICATES targets)
list(SORT targets)
foreach(target ${targets})
  execute_process(COMMAND ${CMAKE_COMMAND} -E echo "${target}")
endforeach()
