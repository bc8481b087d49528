# The installable CMake package (docs/ARCHITECTURE.md, "Using enmpc from your CMake project"):
# `cmake --install` puts the headers, the libraries, the `enmpc` tool and enmpcConfig.cmake in the
# prefix, and find_package(enmpc) gives
#   enmpc::core     header-only core (include/enmpc), needs nothing
#   enmpc::c        C interface <enmpc/enmpc.h>, double;  enmpc::c_float the same in float
#   enmpc::sim      the simulation library, headers <enmpc/sim/*.hpp>
#   enmpc::enmpc    the command-line tool (an imported executable)
# Two export sets, so that a consumer of the core alone (component `core`) needs none of the
# simulation library's dependencies. tools/package_check.sh builds examples/consumer against it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ENMPC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/enmpc)

set_target_properties(enmpc_core PROPERTIES EXPORT_NAME core)
set_target_properties(enmpc_c PROPERTIES EXPORT_NAME c)
set_target_properties(enmpc_c_float PROPERTIES EXPORT_NAME c_float)
set_target_properties(enmpc_sim PROPERTIES EXPORT_NAME sim)

# Core and C interface: include/enmpc/**/*.hpp and enmpc.h as they are in the source tree.
install(DIRECTORY include/enmpc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(TARGETS enmpc_core enmpc_c enmpc_c_float EXPORT enmpcCoreTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT enmpcCoreTargets NAMESPACE enmpc:: DESTINATION ${ENMPC_INSTALL_CMAKEDIR})

# Simulation library: its interface (docs/ARCHITECTURE.md, "What is interface") and the headers
# these include, into include/enmpc/sim, so consumers write #include <enmpc/sim/simulation.hpp>.
# They include each other by file name ("scenario.hpp") and the core by "enmpc/...", both of
# which resolve from there; tools/package_check.sh compiles each one alone against the installed
# tree, so a missing include fails there. The loop adapters, the plug-ins, the sweep machinery
# and the writers' internals are private to the library.
set(ENMPC_SIM_INTERFACE_HEADERS
    # the interface
    scenario.hpp scenario_file.hpp settings.hpp overrides.hpp simulation.hpp metrics.hpp
    writers.hpp trace_sink.hpp trace_writers.hpp external_loop.hpp plugin_registry.hpp
    controller_table.hpp metric_table.hpp
    # what it includes
    csv_stream.hpp disturbance_metrics.hpp duration_histogram.hpp error_quadrature.hpp
    drive_quality.hpp energy_ledger.hpp file_digest.hpp plant_point.hpp profiles.hpp
    run_statistics.hpp setting.hpp)
list(TRANSFORM ENMPC_SIM_INTERFACE_HEADERS PREPEND src/sim/)
install(FILES ${ENMPC_SIM_INTERFACE_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/enmpc/sim)
# The tool links with the run path of its shared dependencies (hdf5, openmpi); built with it
# already, the install copies it as is (rewriting it fails on the trailing ':' CMake leaves there).
set_target_properties(enmpc PROPERTIES BUILD_WITH_INSTALL_RPATH ON INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS enmpc_sim enmpc EXPORT enmpcSimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT enmpcSimTargets NAMESPACE enmpc:: DESTINATION ${ENMPC_INSTALL_CMAKEDIR})

# enmpc_sim is static: its private dependencies are linked by the consumer, so the config file
# finds each of them again (the pkg-config ones under the same PkgConfig:: names).
if(ENMPC_WITH_MPI)
  set(ENMPC_PACKAGE_WITH_MPI ON)
  set(ENMPC_MPI_NOTE ", and MPI (this build has ENMPC_WITH_MPI)")
else()
  set(ENMPC_PACKAGE_WITH_MPI OFF)
  set(ENMPC_MPI_NOTE "")
endif()
configure_package_config_file(cmake/enmpcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/enmpcConfig.cmake INSTALL_DESTINATION ${ENMPC_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the interface, so 0.1 accepts 0.1.* only.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/enmpcConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/enmpcConfig.cmake
        ${CMAKE_CURRENT_BINARY_DIR}/enmpcConfigVersion.cmake
        DESTINATION ${ENMPC_INSTALL_CMAKEDIR})
