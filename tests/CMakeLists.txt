find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest binary per file; every test is registered with ctest.
function(enmpc_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE enmpc::sim GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

enmpc_add_test(test_inverter test_inverter.cpp)
enmpc_add_test(test_model test_model.cpp)
enmpc_add_test(test_suggest test_suggest.cpp)
enmpc_add_test(test_enmpc test_enmpc.cpp)
enmpc_add_test(test_estimator test_estimator.cpp)
enmpc_add_test(test_profiles_metrics test_profiles_metrics.cpp)
enmpc_add_test(test_metric_table test_metric_table.cpp)
target_compile_definitions(test_metric_table PRIVATE ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
enmpc_add_test(test_closed_loop test_closed_loop.cpp)
enmpc_add_test(test_scenario_file test_scenario_file.cpp)
target_compile_definitions(test_scenario_file PRIVATE ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

enmpc_add_test(test_cli test_cli.cpp)
target_compile_definitions(test_cli PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>"
  ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli enmpc)
# enmpc-reproduce, the study tool of studies/reproduction.
enmpc_add_test(test_reproduce test_reproduce.cpp)
target_compile_definitions(test_reproduce PRIVATE
  ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc-reproduce>" ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_reproduce enmpc-reproduce)

enmpc_add_test(test_search_exact test_search_exact.cpp)
target_include_directories(test_search_exact PRIVATE ${PROJECT_SOURCE_DIR}/bench)
enmpc_add_test(test_tradeoff test_tradeoff.cpp)
# The sphere decoder of the long-horizon current MPC against exhaustive enumeration.
enmpc_add_test(test_sphere_decoder test_sphere_decoder.cpp)
enmpc_add_test(test_fcs_mpc test_fcs_mpc.cpp)
target_include_directories(test_tradeoff PRIVATE ${PROJECT_SOURCE_DIR}/bench)

# Baselines: DTC, FOC with SVPWM, flux estimators.
enmpc_add_test(test_dtc test_dtc.cpp)
enmpc_add_test(test_svpwm test_svpwm.cpp)
enmpc_add_test(test_foc test_foc.cpp)
enmpc_add_test(test_flux_estimators test_flux_estimators.cpp)
# Machines: lim-end-effects, induction, pmsm (+ the PMSM FOC).
enmpc_add_test(test_machines test_machines.cpp)

# Hardening: no heap in the loop, controllers under nonsense, numerical faults,
# determinism, soak.
enmpc_add_test(test_no_heap test_no_heap.cpp)
enmpc_add_test(test_hardening test_hardening.cpp)
enmpc_add_test(test_determinism test_determinism.cpp)
target_compile_definitions(test_determinism PRIVATE ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
enmpc_add_test(test_hardening_cli test_hardening_cli.cpp)
target_compile_definitions(test_hardening_cli PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>"
  ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_hardening_cli enmpc)
# 60 s simulated three times, ~5 s in Release: label "soak" (the sanitizer pass skips it).
add_executable(test_soak test_soak.cpp)
target_link_libraries(test_soak PRIVATE enmpc::sim GTest::gtest_main)
gtest_discover_tests(test_soak DISCOVERY_TIMEOUT 60 PROPERTIES LABELS soak)

# C interface: a strict C99 program against the double and the float library.
foreach(lib enmpc_c enmpc_c_float)
  add_executable(test_${lib} c/test_capi.c)
  target_link_libraries(test_${lib} PRIVATE ${lib} m)
  set_target_properties(test_${lib} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
    C_EXTENSIONS OFF LINKER_LANGUAGE CXX)
  target_compile_options(test_${lib} PRIVATE -Wall -Wextra -Werror -pedantic)
  add_test(NAME test_${lib} COMMAND test_${lib})
endforeach()
# The C interface's estimator under bad current samples, in a closed loop on the simulated LIM.
enmpc_add_test(test_capi_estimator test_capi_estimator.cpp)
target_link_libraries(test_capi_estimator PRIVATE enmpc::c)
enmpc_add_test(test_capi_fcs_mpc test_capi_fcs_mpc.cpp)
target_link_libraries(test_capi_fcs_mpc PRIVATE enmpc::c)
# float32 decisions and closed loop against double.
enmpc_add_test(test_float_precision test_float_precision.cpp)
target_include_directories(test_float_precision PRIVATE ${PROJECT_SOURCE_DIR}/bench)

# The streaming sinks against the golden file (tests/data/golden.json).
enmpc_add_test(test_streaming test_streaming.cpp)
target_compile_definitions(test_streaming PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>"
  ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_streaming enmpc)

# Sweeps.
enmpc_add_test(test_sweep test_sweep.cpp)
enmpc_add_test(test_sweep_cli test_sweep_cli.cpp)
target_compile_definitions(test_sweep_cli PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>")
if(ENMPC_WITH_MPI AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_sweep_cli PRIVATE ENMPC_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(test_sweep_cli enmpc)
# The linearised MPC of [10]: model, QP solvers, closed loop, settings.
enmpc_add_test(test_lmpc test_lmpc.cpp)
enmpc_add_test(test_lmpc_solvers test_lmpc_solvers.cpp)
# The active-set solver against Ipopt: per commit every 25th recorded QP (400); all 10,000
# (about 7 minutes) only in the long mode, ENMPC_LONG=1 (tools/test.sh --long), label "soak".
add_executable(test_lmpc_agreement test_lmpc_agreement.cpp)
target_link_libraries(test_lmpc_agreement PRIVATE enmpc::sim GTest::gtest_main)
add_test(NAME LmpcAgreement.ActiveSetAgreesWithIpoptOnEvery25thRecordedQp
  COMMAND test_lmpc_agreement --gtest_filter=LmpcAgreement.ActiveSetAgreesWithIpoptOnEvery25thRecordedQp)
add_test(NAME LmpcAgreement.ActiveSetAgreesWithIpoptOnAllTenThousandRecordedQps
  COMMAND test_lmpc_agreement
    --gtest_filter=LmpcAgreement.ActiveSetAgreesWithIpoptOnAllTenThousandRecordedQps)
# The sample takes ~14 s in Release, ~74 s under the sanitizers, where it runs too: started first
# (COST), it does not finish alone at the end of a -j2 pass.
set_tests_properties(LmpcAgreement.ActiveSetAgreesWithIpoptOnEvery25thRecordedQp PROPERTIES
  COST 100)
set_tests_properties(LmpcAgreement.ActiveSetAgreesWithIpoptOnAllTenThousandRecordedQps PROPERTIES
  LABELS soak TIMEOUT 1500 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
enmpc_add_test(test_lmpc_cli test_lmpc_cli.cpp)
target_compile_definitions(test_lmpc_cli PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>")
add_dependencies(test_lmpc_cli enmpc)

# The executable under hostile use: flags, files, paths, signals.
foreach(name test_reliability_cli test_user_input_cli test_machine_statements)
  enmpc_add_test(${name} ${name}.cpp)
  target_compile_definitions(${name} PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>"
    ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} enmpc)
endforeach()
# Sweep folders, stores, pareto under hostile use (docs/HARDENING.md).
find_package(SQLite3 REQUIRED)
enmpc_add_test(test_sweep_reliability_cli test_sweep_reliability_cli.cpp)
target_compile_definitions(test_sweep_reliability_cli PRIVATE
  ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>")
target_link_libraries(test_sweep_reliability_cli PRIVATE SQLite::SQLite3)
add_dependencies(test_sweep_reliability_cli enmpc)
enmpc_add_test(test_user_text test_user_text.cpp)
enmpc_add_test(test_figure_style test_figure_style.cpp)
add_subdirectory(headers)  # core headers stand alone; the umbrella <enmpc/enmpc.hpp>
# Converters and the generic ENMPC search.
enmpc_add_test(test_npc3 test_npc3.cpp)
enmpc_add_test(test_generic_search test_generic_search.cpp)
# The drive's energy balance per machine x converter pair, device losses by hand.
enmpc_add_test(test_energy_balance test_energy_balance.cpp)
target_include_directories(test_generic_search PRIVATE ${PROJECT_SOURCE_DIR}/bench)
# The measured load and delay = 1 against an enumeration.
enmpc_add_test(test_enmpc_variants test_enmpc_variants.cpp)

# The one golden file, tests/data/golden.json: the default run, every scenario file's runs and the
# bench's decisions as the built enmpc writes them. Regenerate: bash tools/update_goldens.sh.
enmpc_add_test(test_golden test_golden.cpp)
target_compile_definitions(test_golden PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>"
  ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_golden enmpc)
enmpc_add_test(test_percentile test_percentile.cpp)
enmpc_add_test(test_drive_quality test_drive_quality.cpp)
enmpc_add_test(test_integral_error test_integral_error.cpp)
enmpc_add_test(test_plugins test_plugins.cpp)
target_compile_definitions(test_plugins PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>"
  ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_plugins enmpc)
enmpc_add_test(test_closed_loop_converter test_closed_loop_converter.cpp)
enmpc_add_test(test_rotary_plugins test_rotary_plugins.cpp)
target_compile_definitions(test_rotary_plugins PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>"
  ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_rotary_plugins enmpc)
# The speed error between the control instants (docs/metrics.md).
enmpc_add_test(test_continuous_error test_continuous_error.cpp)
# The plug-in tables enumerated: every allowed machine x converter x controller runs, every other
# is refused; every key is read by the file reader and --set.
enmpc_add_test(test_plugin_tables test_plugin_tables.cpp)
# Every generated table of docs/ and studies/ is what this tree's commands write
# (tools/update_docs.sh; run it without CHECK=1 to rewrite them): one test per generator, so
# -j2 runs them side by side. About 10 s (scenarios, drive quality), 20 s (sweeps), 30 s
# (baselines), 60 s (reproduction), 5 s (lmpc) and 1 s (controller) on two cores.
foreach(part scenarios drive_quality sweeps baselines reproduction lmpc controller)
  add_test(NAME docs_generated_${part}
    COMMAND bash ${PROJECT_SOURCE_DIR}/tools/update_docs.sh ${PROJECT_BINARY_DIR} ${part})
  set_tests_properties(docs_generated_${part} PROPERTIES ENVIRONMENT CHECK=1 LABELS docs
    REQUIRED_FILES $<TARGET_FILE:enmpc>)
endforeach()
set_tests_properties(docs_generated_reproduction PROPERTIES REQUIRED_FILES
  "$<TARGET_FILE:enmpc>;$<TARGET_FILE:enmpc-reproduce>")
set_tests_properties(docs_generated_lmpc PROPERTIES REQUIRED_FILES
  "$<TARGET_FILE:enmpc>;$<TARGET_FILE:test_lmpc>")
set_tests_properties(docs_generated_controller PROPERTIES REQUIRED_FILES
  "$<TARGET_FILE:enmpc>;$<TARGET_FILE:test_loss_minimising_flux>")
# The docs' code blocks: every ```toml block accepted verbatim, every path a ```sh block names
# present and the specs its enmpc lines name accepted (docs/TESTING.md).
enmpc_add_test(test_doc_examples test_doc_examples.cpp)
target_compile_definitions(test_doc_examples PRIVATE ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The paper's values beside ours at the end of tools/run.sh (tools/beside_paper.sh): the
# summary.json keys it reads exist.
add_test(NAME run_sh_beside_paper
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/beside_paper_test.sh $<TARGET_FILE:enmpc>)
# The loss-minimising flux reference: closed form, clamp, lag, closed-loop copper loss, keys.
enmpc_add_test(test_loss_minimising_flux test_loss_minimising_flux.cpp)
# Optimal pulse patterns and the ideal-SVPWM curve (docs/opp.md).
enmpc_add_test(test_opp test_opp.cpp)
enmpc_add_test(test_opp_cli test_opp_cli.cpp)
target_compile_definitions(test_opp_cli PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>")
add_dependencies(test_opp_cli enmpc)
# Every plant sub-step point of one run as CSV, for the independent FFT reference of the
# harmonic current (tools/harmonic_reference.py), run as a test where Debian's numpy is.
add_executable(plant_points plant_points.cpp)
target_link_libraries(plant_points PRIVATE enmpc::sim)
if(EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import numpy" RESULT_VARIABLE enmpc_no_numpy
    OUTPUT_QUIET ERROR_QUIET)
  if(enmpc_no_numpy EQUAL 0)
    add_test(NAME harmonic_reference
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/harmonic_reference.py
        --points-tool $<TARGET_FILE:plant_points> --check 0.03)
    set_tests_properties(harmonic_reference PROPERTIES TIMEOUT 600)
  endif()
endif()
# Drive-quality figures of closed-loop runs against the literature's SVPWM/OPP ratio and the
# floor (docs/DRIVE_QUALITY.md).
enmpc_add_test(test_drive_quality_runs test_drive_quality_runs.cpp)
target_compile_definitions(test_drive_quality_runs PRIVATE ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
enmpc_add_test(test_honest_metrics test_honest_metrics.cpp)
