#!/usr/bin/env bash
# Quick start, tests: install what is missing, build everything (Release, with tests and
# benchmarks) and run the whole suite through ctest (GoogleTest, the C99 program, pytest with
# Debian's python3), the Cortex-M images under QEMU (tools/embedded.sh); then the suite built with
# AddressSanitizer + UndefinedBehaviorSanitizer (build/asan, soak tests skipped) and a seeded
# libFuzzer pass of 300,000 executions per target (tools/fuzz.sh --ci). ENMPC_QUICK_TEST=1 stops
# before the sanitizers. After the Release ctest, tools/package_check.sh builds examples/consumer
# against the installed package.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build/test -DCMAKE_BUILD_TYPE=Release -DENMPC_BUILD_TESTS=ON -DENMPC_BUILD_BENCH=ON >/dev/null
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
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DENMPC_BUILD_TESTS=ON \
  -DENMPC_BUILD_BENCH=OFF -DENMPC_BUILD_PYTHON=OFF -DCMAKE_CXX_FLAGS="$sanitize" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build build/asan -j2
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/asan -j2 -LE soak --output-on-failure

# Fuzzing: a fixed, seeded pass of 300,000 executions per target (both at once, about a minute).
bash tools/fuzz.sh --ci
