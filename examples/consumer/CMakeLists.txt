# A project outside the azt tree that uses the installed library:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.16)
project(azt_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(azt REQUIRED)
add_executable(azt_consumer main.cc)
target_link_libraries(azt_consumer PRIVATE azt::models)

# Every installed header, included in one translation unit: an installed
# header that includes an internal one (not installed) fails here.
get_filename_component(azt_include_dir "${azt_DIR}/../../../include" ABSOLUTE)
file(GLOB_RECURSE azt_headers RELATIVE "${azt_include_dir}"
     "${azt_include_dir}/*.h")
set(all_headers_cc "${CMAKE_CURRENT_BINARY_DIR}/all_headers.cc")
set(text "// Generated: every installed azt header.\n")
foreach(h ${azt_headers})
  string(APPEND text "#include \"${h}\"\n")
endforeach()
string(APPEND text "int main() { return 0; }\n")
file(WRITE "${all_headers_cc}" "${text}")
add_executable(azt_all_headers "${all_headers_cc}")
target_link_libraries(azt_all_headers PRIVATE azt::sim azt::estimator azt::io
                      azt::models)
