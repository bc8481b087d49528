#!/usr/bin/env bash
# The one sanitizer build (docs/HARDENING.md): clang-14 with AddressSanitizer and
# UndefinedBehaviorSanitizer on every object, and libFuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link), into build/asan: the GoogleTest suite and the libFuzzer targets
# of fuzz/ come from the same objects. No benchmarks, no Python module.
#   bash tools/sanitized_build.sh                  configure and build everything
#   bash tools/sanitized_build.sh fuzz_controllers  configure and build these targets only
set -euo pipefail
cd "$(dirname "$0")/.."
cxx=$(command -v clang++-14 || command -v clang++)
cc=$(command -v clang-14 || command -v clang)
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
# -O1 with line tables: stack traces name the line, at less build time than -O2 -g.
# NDEBUG as in every other build: toml++'s internal assertions are not its checks of the input.
# Configured every time (cheap when nothing changed), so a change of these flags takes effect.
cmake -S . -B build/asan "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="$sanitize -fsanitize=fuzzer-no-link" -DCMAKE_C_FLAGS="$sanitize" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DENMPC_BUILD_TESTS=ON -DENMPC_BUILD_BENCH=OFF -DENMPC_BUILD_PYTHON=OFF \
  -DENMPC_BUILD_FUZZ=ON >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build build/asan -j2 "${targets[@]}"
