# The plug-ins of src/sim/controllers/ are each one file: a new one needs no line here.
file(GLOB enmpc_controller_plugins CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/controllers/*.cpp)
add_library(enmpc_sim STATIC
  profiles.cpp
  setting.cpp
  scenario.cpp
  simulation.cpp
  flux_estimator.cpp
  settings.cpp
  overrides.cpp
  external_loop.cpp
  one_line.cpp
  suggest.cpp
  scenario_file.cpp
  comparison.cpp
  metrics.cpp
  metric_table.cpp
  writers.cpp
  output_set.cpp
  result_folder.cpp
  bounded_file.cpp
  program_version.cpp
  table_text.cpp
  plot_script.cpp
  figure_style.cpp
  duration_histogram.cpp
  run_statistics.cpp
  disturbance_metrics.cpp
  drive_quality.cpp
  csv_stream.cpp
  trace_writers.cpp
  run_writer.cpp
  input_limits.cpp
  mat_writer.cpp
  lmpc_loop.cpp
  lmpc_solver.cpp
  lmpc_ipopt.cpp
  recorded_steps.cpp
  plugin_registry.cpp
  controller_table.cpp
  ${enmpc_controller_plugins})
add_library(enmpc::sim ALIAS enmpc_sim)
# The version a sweep store records (program_version.hpp); empty in the fuzz project.
set_source_files_properties(program_version.cpp PROPERTIES
  COMPILE_DEFINITIONS "ENMPC_VERSION=\"${enmpc_VERSION}\"")
# Installed, its headers are <enmpc/sim/*.hpp> (cmake/package.cmake).
target_include_directories(enmpc_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
  $<INSTALL_INTERFACE:include>)
# toml++ header-only from a patched copy (cmake/toml_patched.cmake); build-tree only, so the
# installed package needs no toml++.
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/toml_patched.cmake)
target_link_libraries(enmpc_sim PUBLIC enmpc::core fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:enmpc_toml>)
# MAT-files for `enmpc run --format mat` (Debian libmatio-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
target_link_libraries(enmpc_sim PRIVATE PkgConfig::MATIO)

# Sweeps: spec, records, SQLite store, runner, MPI, Pareto fronts.
find_package(SQLite3 REQUIRED)
target_sources(enmpc_sim PRIVATE sweep_spec.cpp sweep_record.cpp sweep_store.cpp sweep_runner.cpp
  sweep_mpi.cpp sweep_pareto.cpp sweep_folder.cpp)
target_link_libraries(enmpc_sim PRIVATE SQLite::SQLite3)
if(ENMPC_WITH_MPI)
  target_compile_definitions(enmpc_sim PRIVATE ENMPC_WITH_MPI=1)
  target_link_libraries(enmpc_sim PRIVATE MPI::MPI_CXX)  # no public header includes mpi.h
endif()
# The linearised MPC's QP solver: Ipopt from Debian (coinor-libipopt-dev), via pkg-config.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
target_link_libraries(enmpc_sim PRIVATE PkgConfig::IPOPT)
# Optimal pulse patterns and the ideal-SVPWM curve (docs/opp.md); the OPP solver uses Ipopt.
target_sources(enmpc_sim PRIVATE opp/pulse_pattern.cpp opp/harmonic_flux.cpp opp/carrier_pwm.cpp
  opp/svpwm_flux.cpp opp/opp_solver.cpp opp/opp_search.cpp opp/opp_table.cpp
  opp/opp_bound.cpp)
