# Google Benchmark programs (Debian package libbenchmark-dev); run from a Release build:
#   build/release/bench/bench_enmpc
find_package(benchmark REQUIRED)

add_executable(bench_enmpc bench_enmpc.cpp)
target_include_directories(bench_enmpc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_enmpc PRIVATE enmpc::sim benchmark::benchmark)

# The results store of `enmpc sweep`; tools/sweep_bench.sh measures the sweep itself.
add_executable(bench_sweep_store bench_sweep_store.cpp)
target_link_libraries(bench_sweep_store PRIVATE enmpc::sim benchmark::benchmark)

# Work against preemption in the tail of the trade-off formulation's step time.
add_executable(bench_step_tail bench_step_tail.cpp)
target_include_directories(bench_step_tail PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_step_tail PRIVATE enmpc::sim benchmark::benchmark)
# The terms of the trade-off cost on recorded closed-loop states (not a timing).
add_executable(cost_terms cost_terms.cpp)
target_include_directories(cost_terms PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cost_terms PRIVATE enmpc::sim fmt::fmt)

# The generic ENMPC search on LIM x 2l and LIM x npc3.
add_executable(bench_generic_search bench_generic_search.cpp)
target_include_directories(bench_generic_search PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_generic_search PRIVATE enmpc::sim benchmark::benchmark)

# The closed loop with and without the energy ledger.
add_executable(bench_closed_loop bench_closed_loop.cpp)
target_link_libraries(bench_closed_loop PRIVATE enmpc::sim benchmark::benchmark)

# The long-horizon current FCS-MPC's step time on recorded states (sphere decoder).
add_executable(bench_fcs_mpc bench_fcs_mpc.cpp)
target_link_libraries(bench_fcs_mpc PRIVATE enmpc::sim benchmark::benchmark)
