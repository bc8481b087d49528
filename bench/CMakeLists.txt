# Google Benchmark programs (Debian package libbenchmark-dev); run from a Release build:
#   build/release/bench/bench_enmpc
find_package(benchmark REQUIRED)

add_executable(bench_enmpc bench_enmpc.cpp)
target_include_directories(bench_enmpc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_enmpc PRIVATE enmpc::sim benchmark::benchmark)

# The results store of `enmpc sweep` (issue 9); tools/sweep_bench.sh measures the sweep itself.
add_executable(bench_sweep_store bench_sweep_store.cpp)
target_link_libraries(bench_sweep_store PRIVATE enmpc::sim benchmark::benchmark)

# The generic ENMPC search on LIM x 2l and LIM x npc3 (issue 12).
add_executable(bench_generic_search bench_generic_search.cpp)
target_include_directories(bench_generic_search PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_generic_search PRIVATE enmpc::sim benchmark::benchmark)
