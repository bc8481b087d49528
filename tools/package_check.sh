#!/usr/bin/env bash
# The installable package (docs/ARCHITECTURE.md, "Using enmpc from your CMake project"), checked
# from an already-built tree (default build/test): install it into a temporary prefix, then
#   1. the install tree holds every core header (include/enmpc) and the simulation library's
#      interface (cmake/package.cmake's list), and no other header of src/sim;
#   2. find_package(enmpc 0.1 COMPONENTS core) loads the core alone, every installed core header
#      compiles against enmpc::core only, and a version 0.2 is refused;
#   3. every installed header compiles in one file against enmpc::sim;
#   4. examples/consumer configures, builds and runs against the prefix, and its rms speed error
#      equals the one the installed `enmpc run` writes for the same 0.3 s experiment.
# Any failure exits non-zero. Usage: bash tools/package_check.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/test}
work=$(mktemp -d "${TMPDIR:-/tmp}/enmpc-package.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "package_check: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >/dev/null

# 1. Headers: every core header, and the sim headers cmake/package.cmake lists (whether that
# list is closed under #include is step 3: each installed header is compiled).
sim_headers=$(sed -n '/^set(ENMPC_SIM_INTERFACE_HEADERS/,/)/p' cmake/package.cmake |
  grep -v '^ *#' | grep -o '[a-z_0-9]*\.hpp')
[ -n "$sim_headers" ] || fail "no ENMPC_SIM_INTERFACE_HEADERS list in cmake/package.cmake"
{
  (cd include && find enmpc -name '*.hpp' -o -name '*.h')
  for h in $sim_headers; do echo "enmpc/sim/$h"; done
} | sort >"$work/expected"
(cd "$prefix/include" && find enmpc -type f) | sort >"$work/installed"
if ! diff "$work/expected" "$work/installed" >"$work/diff"; then
  echo "package_check: the install tree's headers differ from the source tree's (< missing, > extra):" >&2
  cat "$work/diff" >&2
  exit 1
fi
[ -x "$prefix/bin/enmpc" ] || fail "bin/enmpc not installed"

# 2 and 3: two small projects that include every installed header.
mkdir -p "$work/core" "$work/sim"
(cd "$prefix/include" && find enmpc -type f ! -path 'enmpc/sim/*' | sort | sed 's|.*|#include <&>|') \
  >"$work/core/all.cpp"
(cd "$prefix/include" && find enmpc -type f | sort | sed 's|.*|#include <&>|') >"$work/sim/all.cpp"
cat >"$work/core/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.25)
project(enmpc_core_headers LANGUAGES CXX)
find_package(enmpc 0.2 QUIET)
if(enmpc_FOUND)
  message(FATAL_ERROR "find_package(enmpc 0.2) accepted version ${enmpc_VERSION}")
endif()
find_package(enmpc 0.1 REQUIRED COMPONENTS core)
if(TARGET enmpc::sim)
  message(FATAL_ERROR "COMPONENTS core loaded enmpc::sim")
endif()
add_library(all_headers OBJECT all.cpp)
target_link_libraries(all_headers PRIVATE enmpc::core)
EOF
cat >"$work/sim/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.25)
project(enmpc_sim_headers LANGUAGES CXX)
find_package(enmpc 0.1 REQUIRED COMPONENTS sim)
add_library(all_headers OBJECT all.cpp)
target_link_libraries(all_headers PRIVATE enmpc::sim)
EOF
for project in core sim; do
  cmake -S "$work/$project" -B "$work/$project/build" -DCMAKE_PREFIX_PATH="$prefix" \
    >"$work/$project.log" 2>&1 && cmake --build "$work/$project/build" >>"$work/$project.log" 2>&1 ||
    { cat "$work/$project.log" >&2; fail "the installed headers do not compile ($project)"; }
done

# 4. The example consumer, and the installed tool on the same experiment.
cmake -S examples/consumer -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  >"$work/consumer.log" 2>&1 && cmake --build "$work/consumer" -j2 >>"$work/consumer.log" 2>&1 ||
  { cat "$work/consumer.log" >&2; fail "examples/consumer does not build against the package"; }
"$work/consumer/enmpc_consumer" >"$work/consumer.out" || { cat "$work/consumer.out"; fail "enmpc_consumer failed"; }
"$prefix/bin/enmpc" run --duration 0.3 --no-trace --quiet --out "$work/run"
library=$(sed -n 's/^sim: *rms speed error after ramp \([^ ]*\) m\/s$/\1/p' "$work/consumer.out")
tool=$(sed -n 's/.*"rms_speed_error": *\([^,}]*\).*/\1/p' "$work/run/summary.json")
[ -n "$library" ] && [ -n "$tool" ] || fail "no rms speed error (consumer '$library', enmpc run '$tool')"
awk -v a="$library" -v b="$tool" 'BEGIN { exit !(a + 0 == b + 0) }' ||
  fail "enmpc_consumer's rms speed error $library m/s differs from enmpc run's $tool m/s"
cat "$work/consumer.out"
echo "package_check: install tree complete, consumer built and ran against $build ($library m/s as enmpc run)"
