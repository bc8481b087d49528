#!/usr/bin/env bash
# Quick start, tests: install what is missing, then
#   1. build everything (Release, with tests and benchmarks; Ninja) and run the whole suite
#      through ctest (GoogleTest, the C99 program, pytest with Debian's python3);
#   2. install it into a temporary prefix and build examples/consumer against it
#      (tools/package_check.sh);
#   3. the Cortex-M images under QEMU (tools/embedded.sh);
#   4. one clang build with AddressSanitizer + UndefinedBehaviorSanitizer (build/asan,
#      tools/sanitized_build.sh) serving both the suite (soak and docs tests skipped) and the libFuzzer
#      targets, then a seeded fuzz pass of 300,000 executions per target, fuzz_sweep 30,000
#      (tools/fuzz.sh --ci).
# ENMPC_QUICK_TEST=1 stops before the sanitizers. --long (or ENMPC_LONG=1) also runs the long
# tests, which CI does not: LmpcAgreement over all 10,000 recorded QPs (about 7 minutes);
# per commit it checks every 25th of them (docs/TESTING.md).
set -euo pipefail
cd "$(dirname "$0")/.."
[ "${1:-}" = --long ] && export ENMPC_LONG=1
bash tools/install-deps.sh
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S . -B build/test "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DENMPC_BUILD_TESTS=ON \
  -DENMPC_BUILD_BENCH=ON >/dev/null
cmake --build build/test -j2
ctest --test-dir build/test -j2 --output-on-failure
# The installable package: install build/test into a temporary prefix and build and run
# examples/consumer against it (docs/ARCHITECTURE.md).
bash tools/package_check.sh build/test
# Cortex-M7 and M4F images under QEMU: decisions equal to the host's, instruction counts within
# 10 % of the committed baseline (docs/EMBEDDED.md).
bash tools/embedded.sh
[ "${ENMPC_QUICK_TEST:-0}" = 1 ] && exit 0

# Sanitizers (docs/HARDENING.md): any report fails the test that triggers it.
bash tools/sanitized_build.sh
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/asan -j2 -LE "soak|docs" --output-on-failure

# Fuzzing: a fixed, seeded pass of 300,000 executions per target, from the same build.
bash tools/fuzz.sh --ci
