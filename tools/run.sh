#!/usr/bin/env bash
# Quick start, main job: install what is missing, build (Release), run the default scenario
# (the paper's 0 -> 2 m/s experiment) and say where the results are. Extra arguments go to
# `enmpc run`, e.g. `bash tools/run.sh --speed 0.1 --out out/low-speed`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset release -DENMPC_BUILD_TESTS=OFF -DENMPC_BUILD_BENCH=OFF >/dev/null
cmake --build --preset release
./build/release/apps/enmpc/enmpc run "$@"
