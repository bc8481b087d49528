cmake_minimum_required(VERSION 3.25)
project(enmpc VERSION 0.1.0 LANGUAGES C CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Bare-metal Cortex-M images only (presets cortex-m7, cortex-m4f; docs/EMBEDDED.md).
option(ENMPC_EMBEDDED "Cross-build the Cortex-M library and images (needs the toolchain file)" OFF)
if(ENMPC_EMBEDDED)
  add_subdirectory(embedded)
  return()
endif()

option(ENMPC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ENMPC_BUILD_BENCH "Build the Google Benchmark programs" ON)

# Every dependency comes from a Debian package; nothing is downloaded.
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
# MPI spreads `enmpc sweep` over ranks (docs/SWEEPS.md); on when OpenMPI's headers are found.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only; the C++ bindings are deprecated
find_package(MPI COMPONENTS CXX QUIET)
option(ENMPC_WITH_MPI "Build enmpc sweep with MPI (needs libopenmpi-dev)" ${MPI_CXX_FOUND})
if(ENMPC_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "ENMPC_WITH_MPI is ON but MPI was not found (install libopenmpi-dev)")
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-psabi)  # GCC's note on the ABI of the 16-byte SIMD packs
endif()

# core: header-only, no heap, no exceptions, no I/O, no clock reads.
add_library(enmpc_core INTERFACE)
add_library(enmpc::core ALIAS enmpc_core)
target_include_directories(enmpc_core INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(enmpc_core INTERFACE cxx_std_20)

add_subdirectory(src/sim)
add_subdirectory(apps/enmpc)
add_subdirectory(studies/reproduction)  # enmpc-reproduce, the study tool (studies/README.md)
if(ENMPC_BUILD_TESTS)
  enable_testing()  # before the folders below register their tests
endif()
add_subdirectory(src/capi)  # C interface include/enmpc/enmpc.h (docs/EMBEDDED.md)
add_subdirectory(embedded)  # host side: the recorded-state table of the Cortex-M images
option(ENMPC_BUILD_PYTHON "Build the Python module (when pybind11 and python3-dev are found)" ON)
if(ENMPC_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(ENMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ENMPC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# The libFuzzer targets, in the sanitizer tree of tools/sanitized_build.sh (clang only).
option(ENMPC_BUILD_FUZZ "Build the libFuzzer targets of fuzz/ (clang, sanitizers)" OFF)
if(ENMPC_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
# cmake --install and find_package(enmpc) (docs/ARCHITECTURE.md).
include(cmake/package.cmake)
