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
enmpc_add_test(test_enmpc test_enmpc.cpp)
enmpc_add_test(test_estimator test_estimator.cpp)
enmpc_add_test(test_profiles_metrics test_profiles_metrics.cpp)
enmpc_add_test(test_closed_loop test_closed_loop.cpp)
enmpc_add_test(test_scenario_file test_scenario_file.cpp)
target_compile_definitions(test_scenario_file PRIVATE ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

enmpc_add_test(test_cli test_cli.cpp)
target_compile_definitions(test_cli PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>"
  ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli enmpc)

enmpc_add_test(test_search_exact test_search_exact.cpp)
target_include_directories(test_search_exact PRIVATE ${PROJECT_SOURCE_DIR}/bench)

# Baselines of issue 3: DTC, FOC with SVPWM, flux estimators.
enmpc_add_test(test_dtc test_dtc.cpp)
enmpc_add_test(test_svpwm test_svpwm.cpp)
enmpc_add_test(test_foc test_foc.cpp)
enmpc_add_test(test_flux_estimators test_flux_estimators.cpp)

# Hardening (issue 5): no heap in the loop, controllers under nonsense, numerical faults,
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

# Reliability round 2 (issue 8): streaming simulation against outputs captured before it.
enmpc_add_test(test_streaming test_streaming.cpp)
target_compile_definitions(test_streaming PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>"
  ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_streaming enmpc)
foreach(name test_reliability_cli test_user_input_cli)
  enmpc_add_test(${name} ${name}.cpp)
  target_compile_definitions(${name} PRIVATE ENMPC_EXECUTABLE="$<TARGET_FILE:enmpc>"
    ENMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} enmpc)
endforeach()
enmpc_add_test(test_user_text test_user_text.cpp)
