# libFuzzer targets (docs/HARDENING.md), built in the sanitizer tree that also builds the test
# suite (tools/sanitized_build.sh: clang, ASan + UBSan, -fsanitize=fuzzer-no-link on every
# object, ENMPC_BUILD_FUZZ=ON). The sim library compiles toml++ header-only
# (cmake/toml_patched.cmake), so its parser is instrumented too.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ENMPC_BUILD_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-14, as tools/sanitized_build.sh does")
endif()

foreach(target fuzz_scenario_file fuzz_controllers fuzz_user_text fuzz_sweep)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE enmpc::sim)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
