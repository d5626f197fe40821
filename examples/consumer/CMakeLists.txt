# A project outside the azt tree that uses the installed library:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.16)
project(azt_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(azt REQUIRED)
add_executable(azt_consumer main.cc)
target_link_libraries(azt_consumer PRIVATE azt::models)
