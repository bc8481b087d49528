# What enmpc and the study tool enmpc-reproduce (studies/reproduction) share: a scenario file
# run into an output set, and its figures drawn with gnuplot.
add_library(enmpc_cli_support STATIC scenario_runner.cpp plots.cpp gnuplot_run.cpp)
target_include_directories(enmpc_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(enmpc_cli_support PUBLIC enmpc::sim fmt::fmt)

add_executable(enmpc main.cpp run_options.cpp run_command.cpp settings_command.cpp
  bench_command.cpp bench_lmpc.cpp rt_command.cpp)
target_link_libraries(enmpc PRIVATE enmpc::sim enmpc_cli_support CLI11::CLI11 fmt::fmt)
# Sweeps and Pareto fronts.
target_sources(enmpc PRIVATE sweep_command.cpp sweep_progress.cpp pareto_command.cpp)
# Optimal pulse patterns.
target_sources(enmpc PRIVATE opp_command.cpp)
