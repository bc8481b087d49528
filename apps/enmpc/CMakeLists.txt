add_executable(enmpc main.cpp run_options.cpp run_command.cpp plots.cpp scenario_runner.cpp reproduce_command.cpp
  reproduction.cpp
  bench_command.cpp bench_lmpc.cpp rt_command.cpp)
target_link_libraries(enmpc PRIVATE enmpc::sim CLI11::CLI11 fmt::fmt)
# Sweeps and Pareto fronts (issue 9).
target_sources(enmpc PRIVATE sweep_command.cpp sweep_progress.cpp pareto_command.cpp gnuplot_run.cpp)
