# libFuzzer targets (docs/HARDENING.md). A project of its own, built with clang by tools/fuzz.sh:
#   cmake -S fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build/fuzz -j2
cmake_minimum_required(VERSION 3.25)
project(enmpc_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)

# Everything, the sim library included, is instrumented; the sim library compiles toml++
# header-only (cmake/toml_patched.cmake), so its parser is instrumented too.
set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(${sanitize} -fsanitize=fuzzer-no-link)
add_link_options(${sanitize})

get_filename_component(root ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
add_library(enmpc_core INTERFACE)
add_library(enmpc::core ALIAS enmpc_core)
target_include_directories(enmpc_core INTERFACE ${root}/include)

add_subdirectory(${root}/src/sim ${CMAKE_CURRENT_BINARY_DIR}/sim)

foreach(target fuzz_scenario_file fuzz_controllers fuzz_user_text fuzz_sweep)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE enmpc::sim)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
