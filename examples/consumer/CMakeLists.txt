# A project that uses an installed enmpc (docs/ARCHITECTURE.md, "Using enmpc from your CMake
# project"). Configure with the install prefix on CMAKE_PREFIX_PATH:
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(enmpc_consumer LANGUAGES CXX)

find_package(enmpc 0.1 REQUIRED)

add_executable(enmpc_consumer main.cpp)
# enmpc::core: the header-only controller; enmpc::sim: the simulator; enmpc::c: the C interface.
target_link_libraries(enmpc_consumer PRIVATE enmpc::core enmpc::sim enmpc::c)
