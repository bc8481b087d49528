#!/usr/bin/env bash
# Quick start, tests: install what is missing, build everything (Release, with tests and
# benchmarks) and run the whole GoogleTest suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build/test -DCMAKE_BUILD_TYPE=Release -DENMPC_BUILD_TESTS=ON -DENMPC_BUILD_BENCH=ON >/dev/null
cmake --build build/test -j2
ctest --test-dir build/test -j2 --output-on-failure
