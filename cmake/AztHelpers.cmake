# Helpers that keep each module's CMakeLists.txt to a few lines.

# azt_library(NAME SOURCES a.cc b.cc [INTERNAL_HEADERS dir ...] DEPS lib ...)
# Builds library azt_<NAME>; its headers are included as "<module>/<file>.h"
# and installed under include/<module>/, except the folders named in
# INTERNAL_HEADERS (implementation details such as cost functors, which no
# installed header includes).
function(azt_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;INTERNAL_HEADERS;DEPS" ${ARGN})
  add_library(azt_${name} ${ARG_SOURCES})
  target_include_directories(azt_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(azt_${name} PUBLIC ${ARG_DEPS})
  set_target_properties(azt_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(azt::${name} ALIAS azt_${name})
  install(TARGETS azt_${name} EXPORT aztTargets
          ARCHIVE DESTINATION lib LIBRARY DESTINATION lib)
  set(excludes "")
  foreach(dir ${ARG_INTERNAL_HEADERS})
    list(APPEND excludes PATTERN "${dir}" EXCLUDE)
  endforeach()
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/
          DESTINATION include/${name}
          FILES_MATCHING PATTERN "*.h" ${excludes})
endfunction()

# azt_test(MODULE NAME [DEPS ...]): tests/<MODULE>/<NAME>_test.cc -> ctest
# test "<MODULE>.<NAME>". Tests run from the source tree's tests/ folder so
# that ../../shared/data resolves as in CI (AZT_SHARED_DIR overrides).
function(azt_test module name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(target ${module}_${name}_test)
  add_executable(${target} ${name}_test.cc)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} GTest::gtest
                        GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    AZT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${module}.${name} COMMAND ${target})
endfunction()

# azt_benchmark(NAME [DEPS ...]): benchmarks/<NAME>_benchmark.cc
function(azt_benchmark name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name}_benchmark ${name}_benchmark.cc)
  target_link_libraries(${name}_benchmark PRIVATE ${ARG_DEPS}
                        benchmark::benchmark)
endfunction()
