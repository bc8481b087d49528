#!/usr/bin/env bash
# Regenerates tests/data/golden.json (tests/test_golden.cpp says what it pins) from the built
# enmpc, then checks the new file against a second run (a value that differs between runs fails
# here, not later in CI). Review `git diff tests/data/golden.json` and commit it with the change
# that meant to change the results. Never edit golden.json by hand.
#   bash tools/update_goldens.sh              the Release tree build/test (configured as
#                                             tools/test.sh does if it is not there)
#   bash tools/update_goldens.sh build/asan   another configured tree
set -euo pipefail
cd "$(dirname "$0")/.."
tree=${1:-build/test}
if [ ! -f "$tree/CMakeCache.txt" ]; then
  generator=()
  command -v ninja >/dev/null && generator=(-G Ninja)
  cmake -S . -B "$tree" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DENMPC_BUILD_TESTS=ON \
    -DENMPC_BUILD_BENCH=ON >/dev/null
fi
cmake --build "$tree" -j2 --target enmpc test_golden test_streaming
unset ENMPC_TEST_EXECUTABLE  # the tree's own enmpc, never another one
golden=$PWD/tests/data/golden.json
ENMPC_UPDATE_GOLDENS=$golden "$tree/tests/test_golden" --gtest_filter=Golden.Update --gtest_brief=1
"$tree/tests/test_golden" --gtest_filter=-Golden.Update --gtest_brief=1
"$tree/tests/test_streaming" --gtest_brief=1
git --no-pager diff --stat -- tests/data/golden.json 2>/dev/null || true
