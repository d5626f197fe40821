cmake_minimum_required(VERSION 3.16)
project(azt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(AZT_WERROR "Treat compiler warnings as errors" OFF)
option(AZT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AZT_BUILD_TESTS "Build the unit tests" ON)
option(AZT_BUILD_BENCHMARKS "Build the benchmarks" ON)
# OFF: the test executables are not part of `all`; build the ones a ctest
# selection needs by name (scripts/test-targets.cmake). The CI script uses
# it to build each test executable only in the build that runs it.
option(AZT_TESTS_IN_ALL "Build the test executables with the default target" ON)
# ON: the test sources share one precompiled header (gtest, Eigen, common
# standard headers); it saves about 2 s of compile per test source. OFF by
# default because ccache does not cache precompiled-header compiles unless
# told to (sloppiness pch_defines,time_macros).
option(AZT_TEST_PCH "Compile the tests with a shared precompiled header" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake"
     "/usr/share/cmake/geographiclib")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)
if(AZT_WERROR)
  add_compile_options(-Werror)
endif()
if(AZT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen assumes glibc's malloc is 16-byte aligned, but not under ASan
  # (Eigen/src/Core/util/Memory.h): without this the sanitizer build frees
  # Eigen objects allocated inside the system's libceres (built without ASan)
  # with the other allocator scheme, a false heap-buffer-overflow. ASan's
  # malloc is 16-byte aligned on x86-64 as glibc's is.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

include(AztHelpers)

if(AZT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(models)
add_subdirectory(io)
add_subdirectory(estimator)
add_subdirectory(sim)
add_subdirectory(apps)

if(AZT_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# Installation: the azt binary, the libraries, their headers and a CMake
# package so that other projects can find_package(azt) and link azt::<module>.
include(CMakePackageConfigHelpers)
install(EXPORT aztTargets NAMESPACE azt:: DESTINATION lib/cmake/azt)
configure_package_config_file(cmake/aztConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/aztConfig.cmake
  INSTALL_DESTINATION lib/cmake/azt)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/aztConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aztConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/aztConfigVersion.cmake
        DESTINATION lib/cmake/azt)
if(AZT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
