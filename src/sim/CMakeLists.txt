add_library(enmpc_sim STATIC
  profiles.cpp
  plant.cpp
  scenario.cpp
  simulation.cpp
  loop_controller.cpp
  enmpc_loop.cpp
  baseline_loops.cpp
  flux_estimator.cpp
  settings.cpp
  one_line.cpp
  scenario_file.cpp
  comparison.cpp
  metrics.cpp
  writers.cpp
  output_set.cpp
  table_text.cpp
  plot_script.cpp
  duration_histogram.cpp
  run_statistics.cpp
  csv_stream.cpp
  trace_writers.cpp
  run_writer.cpp
  input_limits.cpp)
add_library(enmpc::sim ALIAS enmpc_sim)
target_include_directories(enmpc_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(enmpc_sim PUBLIC enmpc::core fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus)
